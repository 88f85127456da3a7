// Helpers for end-to-end tests of the `vodoe` executable: run it as a user would, capture its
// exit status, standard output and standard error.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "test_paths.h"

namespace vodoe::testing {

struct CliResult {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh scratch directory for one test, under the build tree. The process id keeps it apart
// from other processes: ctest runs every test case of a suite as its own process, in parallel
// under -j, and a suite-wide name would let one case delete the other's files.
inline std::string ScratchDir(const std::string& name) {
  const std::string dir = std::string(vodoe::testing::BuildDir()) + "/test-scratch/" + name + "-" + std::to_string(::getpid());
  const std::string cmd = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) return "/tmp";
  return dir;
}

// Runs `vodoe <args>` through the shell (args are shell words, quoted by the caller).
inline CliResult RunVodoe(const std::string& args, const std::string& scratch = "/tmp") {
  static int counter = 0;
  const std::string base = scratch + "/cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd = std::string("'") + vodoe::testing::VodoeBinary() + "' " + args + " >'" + base + ".out' 2>'" + base + ".err'";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = ReadWholeFile(base + ".out");
  r.err = ReadWholeFile(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace vodoe::testing
