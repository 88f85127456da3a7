// libFuzzer harness of the scenario reader (doe/scenario.h LoadScenarioText, with the YAML
// parse, duplicate-key and UTF-8 checks of doe/yaml_reader.h): any input must either load or be
// refused with a ScenarioError (or std::invalid_argument from a check); anything else — a crash,
// a sanitizer report, another exception — is a finding. See fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "doe/scenario.h"
#include "doe/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vodoe::doe::Scenario s = vodoe::doe::LoadScenarioText(text, "fuzz.yaml");
    (void)vodoe::doe::BuildScenarioDesign(s);
  } catch (const vodoe::doe::ScenarioError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
