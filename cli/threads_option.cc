#include "cli/threads_option.h"

#include <string>

#include "cli/command.h"

namespace po = boost::program_options;

namespace vodoe::cli {

int ThreadsOption(const po::variables_map& vm) {
  const int threads = vm["threads"].as<int>();
  if (threads < 0 || threads > kMaxThreads) {
    throw UsageError("--threads must be 0 (all cores) to " + std::to_string(kMaxThreads) + ", not " +
                     std::to_string(threads));
  }
  return threads;
}

}  // namespace vodoe::cli
