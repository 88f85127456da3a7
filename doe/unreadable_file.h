// Why an input file cannot be opened for reading, in a few words for an error line: every
// command's inputs (scenario, manifest, logs, results files, journals, sweep manifests) name the
// cause that open(2) gave — "permission denied", "it does not exist", "it is a directory" — and
// not a later symptom (a file that cannot be opened is not "not an HDF5 file").
//
//   if (const std::string why = WhyUnreadable(path); !why.empty())
//     throw ScenarioError("cannot open scenario file '" + path + "' for reading: " + why);
#pragma once

#include <string>

namespace vodoe::doe {

// Empty when `path` opens for reading and is not a directory; otherwise the cause (errno's, in
// words: permission denied, it does not exist, a part of the path is not a directory, it is a
// directory, its symbolic links form a loop, or strerror's text).
std::string WhyUnreadable(const std::string& path);

}  // namespace vodoe::doe
