#include "doe/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace vodoe::doe {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The child's environment: vodoe's, with the overrides.
std::vector<std::string> Environment(const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::map<std::string, std::string> set(overrides.begin(), overrides.end());
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    if (!set.count(name)) env.push_back(entry);
  }
  for (const auto& [name, value] : set) env.push_back(name + "=" + value);
  return env;
}

// A pidfd of the child (Linux ≥ 5.3), or -1: then the wait polls.
int PidFd(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
#else
  (void)pid;
  return -1;
#endif
}

// Waits until the child has ended (true) or `timeout` has passed (false), without reaping it, so
// that its process group still exists for the kill.
bool WaitForEnd(pid_t pid, Clock::time_point deadline) {
  const int fd = PidFd(pid);
  bool ended = false;
  if (fd >= 0) {
    for (;;) {
      const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
      if (left <= 0) break;
      pollfd p{.fd = fd, .events = POLLIN, .revents = 0};
      const int r = ::poll(&p, 1, static_cast<int>(std::ceil(std::min(left, 3600.0) * 1000.0)));
      if (r > 0) {
        ended = true;
        break;
      }
      if (r < 0 && errno != EINTR) break;
    }
    ::close(fd);
    if (ended || Clock::now() >= deadline) return ended;
  }
  // Without pidfd: waitid(WNOWAIT) polled every millisecond leaves the child unreaped.
  while (Clock::now() < deadline) {
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

}  // namespace

std::mutex& ChildSpawnMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string ChildProcessResult::Describe() const {
  std::ostringstream s;
  switch (end) {
    case ChildProcessEnd::kExited: s << "exited with status " << exit_status; break;
    case ChildProcessEnd::kSignalled: s << "was killed by signal " << signal << " (" << (::sigdescr_np(signal) ? ::sigdescr_np(signal) : "unknown") << ")"; break;
    case ChildProcessEnd::kTimedOut: s << "was still running after " << std::setprecision(3) << seconds << " s and was killed"; break;
    case ChildProcessEnd::kNotStarted: s << "could not be started: " << error; break;
  }
  return s.str();
}

ChildProcessResult RunChildProcess(const ChildProcessOptions& options) {
  if (options.argv.empty() || options.argv.front().empty()) {
    throw std::invalid_argument("RunChildProcess: no program to run.");
  }
  if (!(options.timeout_seconds > 0.0)) {
    throw std::invalid_argument("RunChildProcess: the time limit must be positive, not " +
                                std::to_string(options.timeout_seconds) + " s.");
  }
  ChildProcessResult result;
  std::vector<char*> argv;
  for (const std::string& a : options.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::vector<std::string> env_text = Environment(options.environment);
  std::vector<char*> envp;
  for (const std::string& e : env_text) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  posix_spawn_file_actions_t files;
  posix_spawnattr_t attributes;
  ::posix_spawn_file_actions_init(&files);
  ::posix_spawnattr_init(&attributes);
  ::posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&files, 1, options.stdout_path.empty() ? "/dev/null" : options.stdout_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::posix_spawn_file_actions_addopen(&files, 2, options.stderr_path.empty() ? "/dev/null" : options.stderr_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // Its own process group (pgid = its pid), every signal at its default and none blocked (an
  // OpenMP worker may block some).
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  ::posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  ::posix_spawnattr_setpgroup(&attributes, 0);
  ::posix_spawnattr_setsigmask(&attributes, &none);
  ::posix_spawnattr_setsigdefault(&attributes, &all);

  const Clock::time_point start = Clock::now();
  pid_t pid = -1;
  std::unique_lock<std::mutex> spawning(ChildSpawnMutex());
  const int spawned = ::posix_spawnp(&pid, argv[0], &files, &attributes, argv.data(), envp.data());
  ::posix_spawn_file_actions_destroy(&files);
  spawning.unlock();
  ::posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    result.end = ChildProcessEnd::kNotStarted;
    result.error = "'" + options.argv.front() + "': " + std::strerror(spawned);
    return result;
  }
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout_seconds));
  const bool ended = WaitForEnd(pid, deadline);
  result.seconds = SecondsSince(start);
  // The child is not reaped yet (a zombie at worst), so its group id cannot have been reused.
  ::kill(-pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!ended) {
    result.end = ChildProcessEnd::kTimedOut;
  } else if (WIFEXITED(status)) {
    result.end = ChildProcessEnd::kExited;
    result.exit_status = WEXITSTATUS(status);
  } else {
    result.end = ChildProcessEnd::kSignalled;
    result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  }
  return result;
}

}  // namespace vodoe::doe
