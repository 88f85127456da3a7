#include "estimation/linear_model/model_terms.h"

#include <algorithm>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& s, const std::string& separators) {
  std::vector<std::string> parts;
  std::string current;
  for (char c : s) {
    if (separators.find(c) != std::string::npos) {
      parts.push_back(Trim(current));
      current.clear();
    } else {
      current += c;
    }
  }
  parts.push_back(Trim(current));
  return parts;
}

}  // namespace

ModelTerms::ModelTerms(std::vector<Term> terms) {
  for (auto& t : terms) {
    if (t.empty()) throw std::invalid_argument("A model term needs at least one factor.");
    std::sort(t.begin(), t.end());
    if (std::adjacent_find(t.begin(), t.end()) != t.end()) {
      throw std::invalid_argument("A model term names the same factor twice.");
    }
  }
  std::stable_sort(terms.begin(), terms.end(),
                   [](const Term& a, const Term& b) { return a.size() < b.size(); });
  for (std::size_t i = 1; i < terms.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (terms[i] == terms[j]) throw std::invalid_argument("A model term is listed twice.");
    }
  }
  terms_ = std::move(terms);
}

ModelTerms ModelTerms::MainEffects(std::size_t factors) { return UpToOrder(factors, 1); }
ModelTerms ModelTerms::TwoWay(std::size_t factors) { return UpToOrder(factors, 2); }

ModelTerms ModelTerms::UpToOrder(std::size_t factors, std::size_t max_order) {
  std::vector<Term> terms;
  // Order by order; within an order, lexicographic in the factor indices (R's and anovan's order).
  for (std::size_t order = 1; order <= std::min(max_order, factors); ++order) {
    std::vector<bool> pick(factors, false);
    std::fill(pick.begin(), pick.begin() + static_cast<std::ptrdiff_t>(order), true);
    do {
      Term t;
      for (std::size_t i = 0; i < factors; ++i) {
        if (pick[i]) t.push_back(i);
      }
      terms.push_back(t);
    } while (std::prev_permutation(pick.begin(), pick.end()));
  }
  return ModelTerms(std::move(terms));
}

ModelTerms ModelTerms::Parse(const std::string& spec, const std::vector<std::string>& names) {
  const std::string s = Trim(spec);
  if (s == "main" || s == "1way" || s == "1-way" || s == "linear") return MainEffects(names.size());
  if (s == "2way" || s == "2-way" || s == "interaction") return TwoWay(names.size());
  if (s == "full") return Full(names.size());
  std::vector<Term> terms;
  for (const auto& item : Split(s, ",")) {
    if (item.empty()) {
      throw std::invalid_argument("The model '" + spec + "' has an empty term; list terms as \"A, B, A*B\".");
    }
    Term t;
    for (const auto& f : Split(item, "*:")) {
      const auto it = std::find(names.begin(), names.end(), f);
      if (it == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw std::invalid_argument("The model term '" + item + "' names '" + f +
                                    "', which is not one of the factors (" + list + ").");
      }
      t.push_back(static_cast<std::size_t>(it - names.begin()));
    }
    terms.push_back(t);
  }
  return ModelTerms(std::move(terms));
}

std::string ModelTerms::Name(std::size_t i, const std::vector<std::string>& names) const {
  std::string name;
  for (std::size_t f : terms_.at(i)) name += (name.empty() ? "" : "*") + names.at(f);
  return name;
}

bool ModelTerms::Contains(const Term& outer, const Term& inner) {
  return outer.size() > inner.size() && std::includes(outer.begin(), outer.end(), inner.begin(), inner.end());
}

std::size_t ModelTerms::FactorsUsed() const {
  std::size_t n = 0;
  for (const auto& t : terms_) n = std::max(n, t.back() + 1);
  return n;
}

}  // namespace vodoe::estimation
