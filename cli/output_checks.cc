#include "cli/output_checks.h"

#include <filesystem>

#include "cli/command.h"

namespace vodoe::cli {

void RefuseOutputOverInputs(const std::string& option, const std::string& output, const std::vector<InputFile>& inputs) {
  namespace fs = std::filesystem;
  for (const InputFile& input : inputs) {
    std::error_code ec;
    // equivalent() follows links on both sides and compares device and inode; false (with ec
    // set) when either does not exist.
    if (input.path.empty() || !fs::equivalent(output, input.path, ec) || ec) continue;
    const std::string same = output == input.path ? "" : " (the same file as '" + input.path + "')";
    throw UsageError(option + " '" + output + "' is the " + input.role + " this command reads" + same +
                     "; writing there would destroy it, so choose another output path");
  }
}

std::vector<InputFile> ManifestInputs(const doe::Manifest& manifest, const std::string& manifest_path) {
  std::vector<InputFile> inputs = {{"manifest", manifest_path}};
  for (const doe::ManifestFlight& f : manifest.flights) {
    for (const doe::LogSpec* log : {&f.vo, &f.mocap}) {
      inputs.push_back({"log of flight '" + f.name + "'", log->path});
      if (!log->times_path.empty()) inputs.push_back({"times file of flight '" + f.name + "'", log->times_path});
    }
  }
  return inputs;
}

}  // namespace vodoe::cli
