#include "doe/generator_parser.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <stdexcept>

namespace vodoe::doe {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

int FindFactorByName(const std::string& name, const std::vector<Factor>& factors) {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (factors[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int FactorOfLetter(char letter, const std::vector<Factor>& factors, const std::string& where) {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (FactorLetter(static_cast<int>(i)) == letter) return static_cast<int>(i);
  }
  std::string range = std::string("A") + (factors.size() > 1 ? std::string("-") + FactorLetter(static_cast<int>(factors.size()) - 1) : "");
  throw std::invalid_argument(where + ": '" + std::string(1, letter) + "' is neither a factor name nor the letter of "
                              "one of the " + std::to_string(factors.size()) + " factors (" + range + ")");
}

}  // namespace

Word ParseWord(const std::string& raw, const std::vector<Factor>& factors, const std::string& where, int* sign) {
  std::string text = Trim(raw);
  int s = +1;
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) {
    if (!sign) throw std::invalid_argument(where + ": '" + raw + "' may not carry a sign");
    s = text[0] == '-' ? -1 : +1;
    text = Trim(text.substr(1));
  }
  if (sign) *sign = s;
  if (text.empty()) throw std::invalid_argument(where + ": '" + raw + "' names no factor");
  std::vector<int> members;
  if (text.find('*') != std::string::npos || FindFactorByName(text, factors) >= 0) {
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t star = text.find('*', start);
      const std::string token = Trim(text.substr(start, star == std::string::npos ? std::string::npos : star - start));
      int index = FindFactorByName(token, factors);
      if (index < 0 && token.size() == 1) index = FactorOfLetter(token[0], factors, where);
      if (index < 0) {
        std::string known;
        for (const auto& f : factors) known += (known.empty() ? "" : ", ") + f.name;
        throw std::invalid_argument(where + ": '" + raw + "' names the unknown factor '" + token + "' (factors: " + known + ")");
      }
      members.push_back(index);
      if (star == std::string::npos) break;
      start = star + 1;
    }
  } else {
    for (char c : text) {
      if (std::isspace(static_cast<unsigned char>(c))) continue;
      members.push_back(FactorOfLetter(c, factors, where));
    }
  }
  Word word = 0;
  for (int m : members) {
    const Word bit = Word{1} << m;
    if (word & bit) {
      throw std::invalid_argument(where + ": '" + raw + "' names factor '" + factors[static_cast<std::size_t>(m)].name + "' twice");
    }
    word |= bit;
  }
  return word;
}

std::vector<Generator> ParseGenerators(const std::vector<std::string>& texts, const std::vector<Factor>& factors) {
  std::vector<Generator> generators;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string where = "design.generators[" + std::to_string(i) + "]";
    const std::string& text = texts[i];
    const auto eq = text.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(where + ": '" + text + "' is not of the form 'E = ABC' or 'light = height*tav*yf'");
    }
    Generator g;
    const Word lhs = ParseWord(text.substr(0, eq), factors, where);
    if (WordLength(lhs) != 1) {
      throw std::invalid_argument(where + ": the left side of '" + text + "' must name exactly one factor");
    }
    g.factor = std::countr_zero(lhs);
    g.base = ParseWord(text.substr(eq + 1), factors, where, &g.sign);
    if (g.base & lhs) {
      throw std::invalid_argument(where + ": '" + text + "' defines a factor in terms of itself");
    }
    generators.push_back(g);
  }
  return generators;
}

}  // namespace vodoe::doe
