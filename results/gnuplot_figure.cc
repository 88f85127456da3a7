#include "results/gnuplot_figure.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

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

}  // namespace

GnuplotRun RunGnuplot(const std::string& gnuplot, const GnuplotWorkspace& workspace, const std::string& name,
                      const std::string& script, const std::string& png) {
  GnuplotRun run;
  const std::string partial = PartialPath(png);
  std::error_code ec;
  fs::remove(partial, ec);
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
  // posix_spawnp, not system(): no shell parses the paths, and a missing executable is reported
  // as ENOENT here rather than as a shell's exit status 127.
  const int spawned = posix_spawnp(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    run.error = spawned == ENOENT ? "the gnuplot executable '" + gnuplot + "' was not found on PATH"
                                  : "gnuplot '" + gnuplot + "' could not be started: " + std::strerror(spawned);
    return run;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      run.error = std::string("waiting for gnuplot failed: ") + std::strerror(errno);
      return run;
    }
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
    fs::remove(partial, ec);
    return run;
  }
  if (!fs::exists(partial, ec) || fs::file_size(partial, ec) == 0) {
    run.error = "gnuplot wrote no image to '" + partial + "'";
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
