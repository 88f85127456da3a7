#include "doe/scenario_sections.h"

#include "doe/yaml_reader.h"

namespace vodoe::doe {

void ParseSimulationSections(const YamlReader& root, SimulationSections& /*sections*/) {
  for (const char* key : {"flight", "error_model"}) {
    if (root.Has(key)) root.Fail(key, "this build of vodoe does not simulate flights yet");
  }
}

}  // namespace vodoe::doe
