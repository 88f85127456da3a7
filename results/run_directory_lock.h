// An advisory lock on the output of a command in a run directory — `vodoe run`, `--resume`,
// `vodoe merge`, `vodoe sweep` — held from before the first file is touched until the command
// ends, so that two processes never append to one journal or write one results file at once.
//
//   // before reading or creating DIR/results.journal and DIR/results.h5:
//   const RunDirectoryLock lock = RunDirectoryLock::Acquire("out/thesis", "results", "vodoe run");
//   ...                                            // released when `lock` goes out of scope
//
// The lock is flock(2) LOCK_EX | LOCK_NB on the file DIR/NAME.lock, which holds the PID and the
// command of the holder for the refusal message of the next process. The kernel releases a
// flock when its process ends in any way (kill -9 included), so a lock file left behind never
// blocks: the next process takes the lock and writes its own PID. The holder removes the file on
// release (a command that ends or refuses leaves no lock file behind); a process that opened the
// old file and took its flock after that checks that the file it holds is still the one at the
// path, and opens the path again when not — so that it and a process creating the new file never
// both "hold" the lock. The descriptor is opened O_CLOEXEC so that a child
// (gnuplot drawing the report) does not inherit the lock and keep it past the command.
//
// One lock per output stem, not per directory: the shards of a cluster run share one --out
// directory (DIR/results.shard-I-of-N.*) and must run at once, so each shard locks its own stem
// ("results.shard-2-of-16"), while a run and a merge that both write DIR/results.h5 lock the
// same "results". flock works on local file systems and, on Linux ≥ 2.6.12, on NFS (emulated
// with POSIX byte-range locks through lockd).
#pragma once

#include <stdexcept>
#include <string>

namespace vodoe::results {

// The lock is held by another process (the message names its PID and command), or the lock
// file cannot be created (the message names the path and the system's reason).
class RunDirectoryLockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunDirectoryLock {
 public:
  // Takes the lock DIRECTORY/NAME.lock; `directory` must exist. `command` ("vodoe run --resume")
  // is written into the file for the message another process prints. Never waits: a lock held
  // elsewhere throws at once.
  static RunDirectoryLock Acquire(const std::string& directory, const std::string& name, const std::string& command);

  RunDirectoryLock(RunDirectoryLock&& other) noexcept;
  RunDirectoryLock& operator=(RunDirectoryLock&&) = delete;
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;
  ~RunDirectoryLock();  // releases the lock (closes the descriptor); the file stays

  const std::string& path() const { return path_; }

 private:
  RunDirectoryLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

}  // namespace vodoe::results
