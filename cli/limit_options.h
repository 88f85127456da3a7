// The `--max-flights`, `--max-memory` and `--max-disk` options of the commands that run
// campaigns (run, sweep): each overrides the scenario's `limits:` key of the same meaning, and
// the messages of doe/resource_limits.h name both.
//
//   AddLimitOptions(desc, "run (or shard)");
//   const doe::ResourceLimits limits = WithLimitOptions(doe::ScenarioLimits(scenario), vm);   // UsageError when < 0
#pragma once

#include <string>

#include <boost/program_options.hpp>

#include "doe/resource_limits.h"

namespace vodoe::cli {

// Adds the three options; `what` names what they bound in the help ("run (or shard)", "sweep").
void AddLimitOptions(boost::program_options::options_description& desc, const std::string& what);

// `limits` with every limit option given on the command line in place of the scenario's value.
// Throws UsageError for --max-flights below 1 or a negative --max-memory / --max-disk.
doe::ResourceLimits WithLimitOptions(doe::ResourceLimits limits, const boost::program_options::variables_map& vm);

}  // namespace vodoe::cli
