// A list of levels of a quantitative factor as a scenario writes it (`levels: [100, 175, 250]`):
// the numbers and their labels as written, ascending and distinct — the form the design search's
// level sets (studies.plan.search.levels) and the augmentation's new levels
// (studies.plan.augment.levels) share.
//
//   NumericLevels l = ParseNumericLevels(entry, 2, "expected a list of two or more numbers, e.g. [100, 175, 250]");
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "doe/factor.h"

namespace vodoe::doe {

class YamlReader;

struct NumericLevels {
  std::vector<double> values;        // ascending, distinct, finite
  std::vector<std::string> labels;   // as written ("175")
};

// The `levels` key of `entry`: a sequence of at least `at_least` numbers (else `entry.Fail("levels",
// expected)`), each finite (else "levels[i]: expected a finite number, found …"), ascending, each
// once (else "levels[i]: expected levels in ascending order, each once; …").
NumericLevels ParseNumericLevels(const YamlReader& entry, std::size_t at_least, const std::string& expected);

// The `factor` key of `entry`: the index in `factors` of the factor of that name (else
// entry.Fail("factor", "'NAME' is not a factor of the scenario")), which must be quantitative (else
// entry.Fail("factor", "'NAME' is qualitative; " + why_numbers)).
std::size_t ParseQuantitativeFactor(const YamlReader& entry, const std::vector<Factor>& factors, const std::string& why_numbers);

}  // namespace vodoe::doe
