// The `--threads` option of the commands that fly (run, power, simulate): 0 for all cores, or
// a count up to kMaxThreads.
//
//   desc.add_options()("threads", po::value<int>()->default_value(0), "OpenMP threads");
//   const int threads = ThreadsOption(vm);        // UsageError outside 0..kMaxThreads
#pragma once

#include <boost/program_options.hpp>

namespace vodoe::cli {

// The most OpenMP threads a command accepts: more is a typing error that would start that many
// threads.
inline constexpr int kMaxThreads = 1024;

// The value of `--threads` (an int option), checked to lie in 0 (all cores) .. kMaxThreads.
int ThreadsOption(const boost::program_options::variables_map& vm);

}  // namespace vodoe::cli
