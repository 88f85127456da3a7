// The check every command makes before it writes: no output path may be, or link to, a file the
// command reads, since writing it would destroy the input (`vodoe export R.h5 --out R.h5` used
// to truncate the results file it was exporting, with exit 0).
//
//   RefuseOutputOverInputs("--kalibr-out", kalibr, {{"--csv file", csv}});        // UsageError
//   RefuseOutputOverInputs("--out", dir + "/report.html", {{"results file", results}});
#pragma once

#include <string>
#include <vector>

#include "doe/manifest.h"

namespace vodoe::cli {

struct InputFile {
  std::string role;  // what it is, for "… is the ROLE this command reads": "--csv file", "results file"
  std::string path;
};

// Throws UsageError naming `option`, both paths and the input's role when `output` exists and is
// the same file as one of `inputs` (the same inode: equal paths, a symbolic or hard link). An
// output that does not exist yet cannot be an input.
void RefuseOutputOverInputs(const std::string& option, const std::string& output, const std::vector<InputFile>& inputs);

// What a manifest makes `analyze` and `fit` read: the manifest file itself, and each flight's VO
// and MOCAP logs and KITTI times files (their roles name the flight).
std::vector<InputFile> ManifestInputs(const doe::Manifest& manifest, const std::string& manifest_path);

}  // namespace vodoe::cli
