// The `vodoe` executable: dispatches to the subcommands of cli/command_table.cc.
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "results/hdf5_exit.h"

int main(int argc, char** argv) {
  vodoe::results::DisableHdf5ExitCleanup();  // a full disk is an error line, not a crash at exit
  std::vector<std::string> args(argv + 1, argv + argc);
  std::ios::sync_with_stdio(false);
  const int status = vodoe::cli::RunVodoe(args, std::cout, std::cerr);
  std::cout.flush();
  return status;
}
