// A factor of an experiment: a name, and two or more levels that are either numbers with a
// unit (quantitative: height in m, TAV in rad/s, light in lx) or names (qualitative: yaw
// following "no"/"yes"). Factors are lettered A, B, C … in scenario order for generators.
#pragma once

#include <string>
#include <vector>

namespace vodoe::doe {

enum class FactorKind { kQuantitative, kQualitative };

struct Factor {
  std::string name;                 // as in the scenario, e.g. "tav"
  std::string unit;                 // SI unit of a quantitative factor, "" otherwise
  FactorKind kind = FactorKind::kQuantitative;
  std::vector<double> values;       // one per level, in scenario order: the number (quantitative) or NaN
  std::vector<std::string> labels;  // every kind: the level names ("1", "0.2", "no", "yes")

  int LevelCount() const { return static_cast<int>(labels.size()); }
  bool IsQuantitative() const { return kind == FactorKind::kQuantitative; }
};

// The letter of factor `index` in generators and alias words: A … Z, then a … z.
char FactorLetter(int index);

}  // namespace vodoe::doe
