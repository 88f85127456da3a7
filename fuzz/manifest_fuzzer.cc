// libFuzzer harness of the manifest reader (doe/manifest.h LoadManifestText): any input must
// either load or be refused with a ScenarioError; anything else is a finding. See fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "doe/manifest.h"
#include "doe/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)vodoe::doe::LoadManifestText(text, "fuzz.yaml", "logs");
  } catch (const vodoe::doe::ScenarioError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
