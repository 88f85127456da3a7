#include "cli/limit_options.h"

#include <cstdint>

#include "cli/command.h"

namespace vodoe::cli {

namespace po = boost::program_options;

void AddLimitOptions(po::options_description& desc, const std::string& what) {
  desc.add_options()("max-flights", po::value<std::int64_t>(),
                     ("refuse a " + what + " of more flights (default: the scenario's limits.max_flights, 1000000)").c_str())(
      "max-memory", po::value<double>(),
      ("refuse a " + what + " whose estimated memory exceeds this many MB (default: limits.max_memory_mb, or 80% of RAM)")
          .c_str())(
      "max-disk", po::value<double>(),
      ("refuse a " + what +
       " whose estimated output exceeds this many MB (default: limits.max_disk_mb, or the free space of --out)")
          .c_str());
}

doe::ResourceLimits WithLimitOptions(doe::ResourceLimits limits, const po::variables_map& vm) {
  if (vm.count("max-flights")) limits.max_flights = vm["max-flights"].as<std::int64_t>();
  if (vm.count("max-memory")) limits.max_memory_mb = vm["max-memory"].as<double>();
  if (vm.count("max-disk")) limits.max_disk_mb = vm["max-disk"].as<double>();
  if (limits.max_flights < 1) throw UsageError("--max-flights must be at least 1");
  if (limits.max_memory_mb < 0 || limits.max_disk_mb < 0) throw UsageError("--max-memory and --max-disk must be >= 0 (MB)");
  return limits;
}

}  // namespace vodoe::cli
