// The terms of a factorial linear model: each term is a set of factors (a main effect has one,
// a two-factor interaction two, …), always listed in model order (the order of the factors in
// the table), so that an interaction is named "A*B" and never "B*A".
//
//   ModelTerms terms = ModelTerms::TwoWay(4);                    // thesis' "2-way" model
//   ModelTerms same = ModelTerms::Parse("height, tav, height*tav", data.Names());
//   terms.Name(2, data.Names());                                  // "height*tav"
//
// The models of the thesis (sections 2.3, 3.3): "1-way" = main effects only, "2-way" = main
// effects plus every two-factor interaction; `Full` adds every interaction up to k factors.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace vodoe::estimation {

// One model term: the indices of its factors in the table, ascending.
using Term = std::vector<std::size_t>;

class ModelTerms {
 public:
  ModelTerms() = default;
  // Terms are sorted by order (main effects first, then 2-way, …) keeping the given order within
  // an order; duplicates and an empty term are rejected (std::invalid_argument).
  explicit ModelTerms(std::vector<Term> terms);

  // Main effects of `factors` factors (the thesis' 1-way model).
  static ModelTerms MainEffects(std::size_t factors);
  // Main effects and all two-factor interactions (the thesis' 2-way model).
  static ModelTerms TwoWay(std::size_t factors);
  // All interactions up to order `max_order` (Full = max_order = factors).
  static ModelTerms UpToOrder(std::size_t factors, std::size_t max_order);
  static ModelTerms Full(std::size_t factors) { return UpToOrder(factors, factors); }
  // "main" | "1way" | "2way" | "full" | an explicit list such as "A, B, A*B" (factor names of
  // `names`; `:` is accepted for `*`). Throws naming an unknown factor or a malformed term.
  static ModelTerms Parse(const std::string& spec, const std::vector<std::string>& names);

  std::size_t Size() const { return terms_.size(); }
  const Term& operator[](std::size_t i) const { return terms_[i]; }
  const std::vector<Term>& Terms() const { return terms_; }
  // "A*B" with the factor names of `names`.
  std::string Name(std::size_t i, const std::vector<std::string>& names) const;
  // True when term `outer` contains every factor of term `inner` and more (marginality, Type II).
  static bool Contains(const Term& outer, const Term& inner);
  // The largest factor index used plus one (0 for no terms).
  std::size_t FactorsUsed() const;

 private:
  std::vector<Term> terms_;
};

}  // namespace vodoe::estimation
