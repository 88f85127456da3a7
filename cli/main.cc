// The `vodoe` executable: dispatches to the subcommands of cli/command_table.cc.
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::ios::sync_with_stdio(false);
  const int status = vodoe::cli::RunVodoe(args, std::cout, std::cerr);
  std::cout.flush();
  return status;
}
