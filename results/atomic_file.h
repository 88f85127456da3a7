// Writing a file so that a failure never costs the earlier one: the text goes to a partial file
// beside the target (created afresh with O_EXCL and O_NOFOLLOW, so a planted symbolic link is
// refused instead of followed), is flushed and synced, and only then renamed over the target. A
// full disk, a write error or a kill leaves the earlier file as it was, and no partial file.
//
//   WriteFileAtomically("out/power.csv", text, "the power table");   // throws std::runtime_error
//   PreparePartialPath("out/results.h5.partial");  // before a library (HDF5, gnuplot) creates it
//
// Every message is one sentence naming the file, what was being written and the system's reason.
#pragma once

#include <string>

namespace vodoe::results {

// Writes `text` to `path` through `path` + ".partial" and a rename. `what` names the content in
// messages ("the Kalibr summary"). Throws std::runtime_error: the partial file cannot be created
// (a symbolic link or other non-regular file there, a directory that does not exist or is not
// writable), the write or sync fails (disk full), or the rename fails; the target is untouched.
void WriteFileAtomically(const std::string& path, const std::string& text, const std::string& what);

// Makes `partial` ready for a writer that creates it itself: a regular file left there by a
// killed run is removed; a symbolic link, directory or other non-regular file is refused with a
// std::runtime_error naming it, because the writer would follow or fail on it.
void PreparePartialPath(const std::string& partial);

// Throws std::runtime_error when `path` exists and is a symbolic link: for files (locks, journals)
// that are opened in place rather than renamed into place. `what` names the file's role.
void RefuseSymbolicLink(const std::string& path, const std::string& what);

}  // namespace vodoe::results
