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

}  // namespace vodoe::cli
