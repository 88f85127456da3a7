// The scenario files of scenarios/ embedded in the binary at build time, by file stem
// ("thesis" for scenarios/thesis.yaml), so that the CLI has a default without any file.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace vodoe::scenarios {

const std::map<std::string, std::string_view>& Embedded();

}  // namespace vodoe::scenarios
