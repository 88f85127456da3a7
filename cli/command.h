// What a `vodoe` subcommand is: a function from its arguments to an exit status, writing its
// result to `out`. Commands throw UsageError for bad options (exit 2) and any other
// std::exception for bad input or a failed computation (exit 1); main() prints the one line.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace vodoe::cli {

// Wrong or missing command-line options: the message says which option and what is expected.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The version `vodoe --version` prints and the results files record: project(VERSION) of the
// root CMakeLists.txt, passed in as a compile definition.
inline constexpr const char* kVodoeVersion = VODOE_VERSION;

using CommandFunction = int (*)(const std::vector<std::string>& args, std::ostream& out);

struct Command {
  const char* name;
  const char* summary;  // one line for `vodoe --help`
  CommandFunction run;
};

// Every subcommand, in the order `vodoe --help` lists them (cli/command_table.cc).
const std::vector<Command>& Commands();

// Runs `vodoe <args...>` in-process: dispatch, error lines on `err`, the exit status returned.
int RunVodoe(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace vodoe::cli
