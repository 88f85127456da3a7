// Runs a user's program to its end or to a time limit, without a shell: what an external
// identification method (results/external_ident_method.h) uses once per flight and input.
//
//   ChildProcessResult r = RunChildProcess({.argv = {"python3", "ident.py", "in.h5", "out.json"},
//                                           .stdout_path = "dir/stdout.txt", .stderr_path = "dir/stderr.txt",
//                                           .timeout_seconds = 30});
//   if (r.end != ChildProcessEnd::kExited || r.exit_status != 0) … r.Describe() …
//
// The program is found on PATH (posix_spawnp; fork/exec semantics, safe from a multi-threaded
// process) and runs in its own process group with stdin from /dev/null and stdout/stderr to the
// given files, signals at their defaults and none blocked. When it ends, and when the time limit
// passes, the whole group is sent SIGKILL, so helpers it left behind (Octave's, a shell's
// children) do not outlive it. The environment is vodoe's with `environment` overriding.
// Thread-safe: every call is independent.
#pragma once

#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace vodoe::doe {

struct ChildProcessOptions {
  std::vector<std::string> argv{};      // argv[0] is the program (a path, or a name on PATH)
  std::string stdout_path{}, stderr_path{};  // created or truncated
  double timeout_seconds = 60.0;        // wall time; the group is killed past it
  std::vector<std::pair<std::string, std::string>> environment{};  // NAME=value set for the child
};

enum class ChildProcessEnd {
  kExited,      // exit_status holds its status
  kSignalled,   // ended by a signal (`signal`) it did not get from us
  kTimedOut,    // still running at the time limit: killed
  kNotStarted,  // `error` says why (no such program, not executable, …)
};

struct ChildProcessResult {
  ChildProcessEnd end = ChildProcessEnd::kNotStarted;
  int exit_status = -1;
  int signal = 0;
  std::string error;
  double seconds = 0.0;  // wall time from the start to the end (or the kill)
  // "exited with status 3", "was killed by signal 11 (Segmentation fault)", "was still running after
  // 30 s and was killed", "could not be started: …".
  std::string Describe() const;
};

// Held while a child is spawned. A file opened without O_CLOEXEC by another thread (the HDF5
// library opens its files so) leaks into every child spawned while it is open, and with it the
// file's lock: hold this mutex while such a file is open, so that no child inherits it.
std::mutex& ChildSpawnMutex();

// Throws std::invalid_argument for an empty argv or a time limit that is not positive; every
// failure of the program itself is in the result.
ChildProcessResult RunChildProcess(const ChildProcessOptions& options);

}  // namespace vodoe::doe
