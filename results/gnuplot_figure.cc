#include "results/gnuplot_figure.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "results/atomic_file.h"

extern char** environ;

namespace vodoe::results {

namespace fs = std::filesystem;

GnuplotWorkspace::GnuplotWorkspace() {
  std::error_code ec;
  fs::path base = fs::temp_directory_path(ec);
  if (ec) base = "/tmp";
  std::string pattern = (base / "vodoe-report-XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr) {
    throw std::runtime_error("Cannot create a temporary directory for the report's figures under '" + base.string() +
                             "': " + std::strerror(errno) + "; set TMPDIR to a writable directory.");
  }
  dir_ = buffer.data();
}

GnuplotWorkspace::~GnuplotWorkspace() {
  std::error_code ignored;
  fs::remove_all(dir_, ignored);
}

std::string GnuplotWorkspace::WriteFile(const std::string& name, const std::string& text) const {
  const std::string path = (dir_ / name).string();
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("Cannot write the figure data file '" + path + "'.");
  return path;
}

std::string PartialPath(const std::string& png) { return png + ".partial"; }

std::string GnuplotNumber(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string GnuplotString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

namespace {

// The first line of gnuplot's messages that says what went wrong ("line 12: undefined variable"),
// or the last non-empty line.
std::string ErrorLine(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last, found;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    last = line;
    if (found.empty() && (line.find("line ") != std::string::npos || line.find("rror") != std::string::npos)) {
      found = line;
    }
  }
  std::string s = found.empty() ? last : found;
  const auto start = s.find_first_not_of(" \t");
  return start == std::string::npos ? "" : s.substr(start);
}

// A PNG ends with its IEND chunk (length 0, type, CRC): a file without it was cut short — on a
// full disk cairo's writes fail but gnuplot still exits 0.
bool IsCompletePng(const std::string& path) {
  static constexpr std::array<unsigned char, 12> kIend = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (!in || size < static_cast<std::streamoff>(8 + kIend.size())) return false;
  in.seekg(size - static_cast<std::streamoff>(kIend.size()));
  std::array<unsigned char, 12> tail{};
  in.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(tail.size()));
  return in && tail == kIend;
}

// Less than 1 MiB free where the figure goes: a failed or cut-short image there is the disk's
// doing, and the message must say so rather than blame gnuplot.
bool NearlyFull(const std::string& png) {
  struct statvfs st {};
  const std::string dir = fs::path(png).parent_path().empty() ? "." : fs::path(png).parent_path().string();
  if (::statvfs(dir.c_str(), &st) != 0) return false;
  return static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize) < 1024.0 * 1024.0;
}

}  // namespace

double GnuplotTimeoutSeconds() {
  const char* text = std::getenv("VODOE_GNUPLOT_TIMEOUT");
  if (text != nullptr) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end != text && *end == '\0' && v > 0.0 && v < 1e6) return v;
  }
  return 120.0;
}

GnuplotRun RunGnuplot(const std::string& gnuplot, const GnuplotWorkspace& workspace, const std::string& name,
                      const std::string& script, const std::string& png) {
  GnuplotRun run;
  const std::string partial = PartialPath(png);
  std::error_code ec;
  try {
    PreparePartialPath(partial);  // gnuplot would follow a planted symbolic link
  } catch (const std::exception& e) {
    run.error = e.what();
    run.write_failed = true;
    return run;
  }
  std::string script_path, log_path = (workspace.Dir() / (name + ".log")).string();
  try {
    script_path = workspace.WriteFile(name + ".gp", script + "\nunset output\n");
  } catch (const std::exception& e) {
    run.error = e.what();
    return run;
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> args = {gnuplot, script_path};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  // Its own process group, so that a timeout kills whatever a wrapper script started too.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  // posix_spawnp, not system(): no shell parses the paths, and a missing executable is reported
  // as ENOENT here rather than as a shell's exit status 127.
  const int spawned = posix_spawnp(&pid, gnuplot.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    run.error = spawned == ENOENT ? "the gnuplot executable '" + gnuplot + "' was not found on PATH"
                                  : "gnuplot '" + gnuplot + "' could not be started: " + std::strerror(spawned);
    return run;
  }
  int status = 0;
  const double timeout = GnuplotTimeoutSeconds();
  const auto start = std::chrono::steady_clock::now();
  auto pause = std::chrono::milliseconds(2);
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      run.error = std::string("waiting for gnuplot failed: ") + std::strerror(errno);
      return run;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout) {
      ::kill(-pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      std::ostringstream s;
      s << "gnuplot did not finish the figure '" << name << "' within " << timeout
        << " s and was stopped (VODOE_GNUPLOT_TIMEOUT sets the limit in seconds)";
      run.error = s.str();
      run.timed_out = true;
      fs::remove(partial, ec);
      return run;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(50));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ostringstream s;
    if (WIFEXITED(status)) {
      s << "gnuplot exited with status " << WEXITSTATUS(status);
    } else {
      s << "gnuplot was ended by signal " << WTERMSIG(status);
    }
    const std::string line = ErrorLine(log_path);
    if (!line.empty()) s << " (" << line << ")";
    run.error = s.str();
    if (NearlyFull(png)) {
      run.error = "the figure '" + name + "' could not be written to '" + partial + "': the disk is full (" + run.error + ")";
      run.write_failed = true;
    }
    fs::remove(partial, ec);
    return run;
  }
  if (!fs::exists(partial, ec) || fs::file_size(partial, ec) == 0 || !IsCompletePng(partial)) {
    const bool written = fs::exists(partial, ec) && fs::file_size(partial, ec) > 0;
    run.write_failed = written || NearlyFull(png);
    run.error = written ? "the image of the figure '" + name + "' in '" + partial + "' is incomplete" +
                              (NearlyFull(png) ? std::string(": the disk is full") : std::string(" (is the disk full?)"))
                        : run.write_failed ? "the figure '" + name + "' could not be written to '" + partial + "': the disk is full"
                                           : "gnuplot wrote no image to '" + partial + "'";
    fs::remove(partial, ec);
    return run;
  }
  fs::rename(partial, png, ec);
  if (ec) {
    run.error = "cannot rename '" + partial + "' to '" + png + "': " + ec.message();
    fs::remove(partial, ec);
    return run;
  }
  run.ok = true;
  return run;
}

}  // namespace vodoe::results
