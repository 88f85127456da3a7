// Up-front limits on what one campaign run may need — flights, memory, disk — and the estimate
// of each from the run sheet, computed before anything is flown or written, so that a typing
// error (`--replicates 1000000000`) is refused at once and leaves nothing behind.
//
//   CampaignNeeds needs = EstimateCampaignNeeds(design.runs.size(), campaigns, shard_count, threads, report);
//   CheckCampaignNeeds(needs, ScenarioLimits(scenario), "out/thesis");   // throws ResourceLimitError
//
// The scenario's optional `limits:` section sets the limits (a command's --max-flights,
// --max-memory, --max-disk override it):
//   limits:
//     max_flights: 1000000   # flights one run or shard may fly (default 1000000)
//     max_memory_mb: 0       # MB of memory the estimate may reach; 0: 80 % of physical memory
//     max_disk_mb: 0         # MB the run may write into --out; 0: the free space there
//     max_flight_seconds: 86400  # the longest one simulated flight may last (flight.trajectory, flight.cells[i], search flight variants)
//
// The estimate is linear in the flights (what the runner holds and writes per flight) plus a
// base and a per-thread working set, with the per-flight figures measured on the thesis
// scenario (bench/RESULTS.md, "Campaign resource estimate") and doubled as a margin; it is a
// guard against orders of magnitude, not a prediction to the megabyte.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vodoe::doe {

class YamlReader;

class ResourceLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ResourceLimits {
  // Most flights one run (or one shard of it) may fly. A million thesis flights take about 17
  // hours on 2 cores and 6 GB of journal; split larger runs with --shard I/N.
  std::int64_t max_flights = 1'000'000;
  // Most memory (MB) the estimate may reach; 0: 80 % of the machine's physical memory.
  double max_memory_mb = 0.0;
  // Most disk (MB) the run may write into its output directory; 0: the free space there now.
  double max_disk_mb = 0.0;
  // Longest flight (s of simulated time) any run may plan; a day by default. The flight's
  // duration times the physics and sensor rates is the work of a flight: `laps: 1e9` used to
  // hang the run's checks for minutes instead of being refused.
  double max_flight_seconds = 86400.0;
};

// The work of one flight of the run: its planned duration and what it steps and samples.
struct FlightWork {
  double seconds = 0.0;        // the longest planned flight of the design
  double physics_steps = 0.0;  // seconds · flight.physics_rate
  double vo_samples = 0.0;     // seconds · flight.vo.rate
  double mocap_samples = 0.0;  // seconds · flight.mocap.rate
};

// What a run needs, estimated before it starts.
struct CampaignNeeds {
  std::int64_t runs = 0;         // of the run sheet
  std::int64_t campaigns = 0;
  std::int64_t flights = 0;      // of this shard: ceil(runs · campaigns / shard_count)
  double memory_bytes = 0.0;
  double disk_bytes = 0.0;
};

// Per flight and per thread figures of the estimate (thesis scenario, measured ×2).
inline constexpr double kMemoryPerFlightBytes = 16e3;   // the FlightResult, its journal copy, HDF5 staging and image
// A run that streams its results (`vodoe run` without a report) keeps a journal offset and the
// Box–Cox responses of each flight: 0.7 kB a flight measured from 100 to 1 000 thesis campaigns.
inline constexpr double kMemoryPerStreamedFlightBytes = 1.5e3;
inline constexpr double kMemoryPerThreadBytes = 32e6;   // one flight being simulated and analysed
inline constexpr double kMemoryBaseBytes = 64e6;        // the program, the scenario, the report
inline constexpr double kDiskPerFlightBytes = 18e3;     // journal line (~6 kB) + results.h5 row (~3 kB)
inline constexpr double kDiskReportBytes = 4e6;         // report.html and its figures
// What a flight being simulated and analysed holds per VO sample (its record's rows, the
// Allan tables, the identification's block-Hankel matrices of 10 block rows × 6 signals) and per
// MOCAP sample, doubled; a thesis flight (~1000 VO samples) is well inside kMemoryPerThreadBytes.
inline constexpr double kMemoryPerVoSampleBytes = 2.5e3;
inline constexpr double kMemoryPerMocapSampleBytes = 2e2;

// `threads` 0: the machine's cores; `report`: report.html and its figures are written too (the
// report reads every flight back); `streamed`: the run streams its results to the file, so without
// a report it holds kMemoryPerStreamedFlightBytes a flight, not kMemoryPerFlightBytes.
// `work` (CheckFlightWork, doe/campaign_checks.h) adds each thread's samples of the flight it holds.
CampaignNeeds EstimateCampaignNeeds(std::int64_t runs, std::int64_t campaigns, int shard_count, int threads,
                                    bool report = true, bool streamed = false, const FlightWork& work = {});

// Throws ResourceLimitError naming what is exceeded, the estimate, the limit and where the limit
// is set. `out_dir` (which need not exist yet) is where the free space is measured when
// max_disk_mb is 0.
void CheckCampaignNeeds(const CampaignNeeds& needs, const ResourceLimits& limits, const std::string& out_dir);

// Throws ResourceLimitError when a study (vodoe power, vodoe plan) would fly more than
// limits.max_flights flights or hold more memory than the limit (each flight's results are kept:
// kMemoryPerFlightBytes a flight). `what` says what sets the count ("--campaigns 1000000000
// (studies.power.campaigns)"), and is named in the message.
void CheckStudyFlights(double flights, const ResourceLimits& limits, const std::string& what);

// The `limits:` section of a scenario file.
ResourceLimits ParseResourceLimits(const YamlReader& r);

// 80 % of the physical memory (sysconf), in MB; 0 when unknown.
double DefaultMemoryLimitMb();

}  // namespace vodoe::doe
