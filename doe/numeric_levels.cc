#include "doe/numeric_levels.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "doe/yaml_reader.h"

namespace vodoe::doe {

NumericLevels ParseNumericLevels(const YamlReader& entry, std::size_t at_least, const std::string& expected) {
  const YAML::Node list = entry.Node()["levels"];
  if (!list.IsSequence() || list.size() < at_least) entry.Fail("levels", expected);
  NumericLevels out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "levels[" + std::to_string(i) + "]";
    char* end = nullptr;
    const std::string text = list[i].IsScalar() ? list[i].Scalar() : "";
    const double v = text.empty() ? std::numeric_limits<double>::quiet_NaN() : std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v)) {
      entry.Fail(key, "expected a finite number, found '" + text + "'");
    }
    if (!out.values.empty() && !(v > out.values.back())) {
      entry.Fail(key, "expected levels in ascending order, each once; " + text + " follows " + out.labels.back());
    }
    out.values.push_back(v);
    out.labels.push_back(text);
  }
  return out;
}

std::size_t ParseQuantitativeFactor(const YamlReader& entry, const std::vector<Factor>& factors, const std::string& why_numbers) {
  const std::string name = entry.Require<std::string>("factor");
  std::size_t f = 0;
  while (f < factors.size() && factors[f].name != name) ++f;
  if (f == factors.size()) entry.Fail("factor", "'" + name + "' is not a factor of the scenario");
  if (!factors[f].IsQuantitative()) entry.Fail("factor", "'" + name + "' is qualitative; " + why_numbers);
  return f;
}

}  // namespace vodoe::doe
