#include "doe/resource_limits.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

// An estimate in the unit that suits it, rounded up to three significant digits (kB, MB, GB:
// 1e3, 1e6, 1e9 bytes, as the limits' MB): 82 kB is not printed as the "0.1 MB" it once rounded
// to, which read as more than a 0.09 MB limit it was below.
std::string Bytes(double bytes) {
  struct Unit {
    double size;
    const char* name;
  };
  static constexpr Unit kUnits[] = {{1e9, "GB"}, {1e6, "MB"}, {1e3, "kB"}, {1.0, "bytes"}};
  Unit unit = kUnits[3];
  for (const Unit& u : kUnits) {
    if (bytes >= u.size) {
      unit = u;
      break;
    }
  }
  const double value = std::max(0.0, bytes) / unit.size;
  const int decimals = value >= 100 ? 0 : value >= 10 ? 1 : 2;
  const double step = std::pow(10.0, -decimals);
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << std::max(0.0, std::ceil(value / step - 1e-9)) * step;
  std::string text = s.str();
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text + " " + unit.name;
}

// A limit as the user gave it, in MB: "0.01 MB" must not print as the "0.1 MB" an estimate
// rounds up to, or the message contradicts the option it quotes.
std::string LimitMegabytes(double mb) {
  std::ostringstream s;
  s.precision(6);
  s << mb << " MB";
  return s.str();
}

// The free space of the file system that will hold `dir`: of `dir` or its nearest existing
// ancestor. Negative when it cannot be measured.
double FreeBytes(const std::string& dir) {
  namespace fs = std::filesystem;
  fs::path p = fs::absolute(dir.empty() ? fs::path(".") : fs::path(dir));
  std::error_code ec;
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  const fs::space_info info = fs::space(p, ec);
  if (ec) return -1.0;
  return static_cast<double>(info.available);
}

}  // namespace

double DefaultMemoryLimitMb() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0.0;
  return 0.8 * static_cast<double>(pages) * static_cast<double>(page) / 1e6;
}

CampaignNeeds EstimateCampaignNeeds(std::int64_t runs, std::int64_t campaigns, int shard_count, int threads,
                                    bool report, bool streamed, const FlightWork& work) {
  CampaignNeeds n;
  n.runs = runs;
  n.campaigns = campaigns;
  const double total = static_cast<double>(runs) * static_cast<double>(campaigns);
  const double shard_flights = std::ceil(total / std::max(1, shard_count));
  // Kept as a double until it is known to fit (a billion campaigns of a million runs).
  n.flights = shard_flights > 9e18 ? INT64_MAX : static_cast<std::int64_t>(shard_flights);
  const int workers = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const double concurrent = std::min<double>(workers, std::max(1.0, shard_flights));
  const double per_flight = streamed && !report ? kMemoryPerStreamedFlightBytes : kMemoryPerFlightBytes;
  const double per_thread = kMemoryPerThreadBytes + work.vo_samples * kMemoryPerVoSampleBytes +
                            work.mocap_samples * kMemoryPerMocapSampleBytes;
  n.memory_bytes = kMemoryBaseBytes + concurrent * per_thread + shard_flights * per_flight;
  n.disk_bytes = (report ? kDiskReportBytes : 0.0) + shard_flights * kDiskPerFlightBytes;
  return n;
}

void CheckCampaignNeeds(const CampaignNeeds& needs, const ResourceLimits& limits, const std::string& out_dir) {
  const std::string per = std::to_string(needs.campaigns) + " campaign" + (needs.campaigns == 1 ? "" : "s") + " x " +
                          std::to_string(needs.runs) + " runs";
  std::ostringstream flights;
  flights << (needs.flights == INT64_MAX ? std::string("more than 9e18") : std::to_string(needs.flights));
  if (needs.flights > limits.max_flights) {
    throw ResourceLimitError("The run would fly " + flights.str() + " flights (" + per + " in this shard), beyond the limit of " +
                             std::to_string(limits.max_flights) +
                             " (limits.max_flights in the scenario, or --max-flights); run fewer campaigns or split "
                             "the run with --shard I/N.");
  }
  const bool memory_default = limits.max_memory_mb <= 0.0;
  const double memory_mb = memory_default ? DefaultMemoryLimitMb() : limits.max_memory_mb;
  if (memory_mb > 0.0 && needs.memory_bytes > memory_mb * 1e6) {
    throw ResourceLimitError("The run of " + flights.str() + " flights (" + per + ") needs an estimated " +
                             Bytes(needs.memory_bytes) + " of memory, beyond the limit of " +
                             (memory_default ? Bytes(memory_mb * 1e6) : LimitMegabytes(memory_mb)) +
                             (memory_default ? " (80 % of this machine's memory)" : "") +
                             "; run fewer campaigns, split the run with --shard I/N, or raise limits.max_memory_mb "
                             "(or --max-memory MB).");
  }
  const bool disk_default = limits.max_disk_mb <= 0.0;
  const double disk_bytes = disk_default ? FreeBytes(out_dir) : limits.max_disk_mb * 1e6;
  if (disk_bytes >= 0.0 && needs.disk_bytes > disk_bytes) {
    throw ResourceLimitError("The run of " + flights.str() + " flights (" + per + ") needs an estimated " +
                             Bytes(needs.disk_bytes) + " of disk in '" + out_dir + "', beyond " +
                             (disk_default ? "the " + Bytes(disk_bytes) + " free there"
                                           : "the limit of " + LimitMegabytes(limits.max_disk_mb)) +
                             "; free space, choose another --out, or " +
                             (disk_default ? "set" : "raise") + " limits.max_disk_mb (or --max-disk MB).");
  }
}

void CheckStudyFlights(double flights, const ResourceLimits& limits, const std::string& what) {
  std::ostringstream count;
  count.precision(4);
  count << flights;
  if (flights > static_cast<double>(limits.max_flights)) {
    throw ResourceLimitError("The study would fly " + count.str() + " flights (" + what + "), beyond the limit of " +
                             std::to_string(limits.max_flights) +
                             " (limits.max_flights in the scenario); give fewer campaigns or replicates.");
  }
  const bool memory_default = limits.max_memory_mb <= 0.0;
  const double memory_mb = memory_default ? DefaultMemoryLimitMb() : limits.max_memory_mb;
  const double needed = kMemoryBaseBytes + flights * kMemoryPerFlightBytes;
  if (memory_mb > 0.0 && needed > memory_mb * 1e6) {
    throw ResourceLimitError("The study of " + count.str() + " flights (" + what + ") keeps every flight's results: an " +
                             "estimated " + Bytes(needed) + " of memory, beyond the limit of " +
                             (memory_default ? Bytes(memory_mb * 1e6) : LimitMegabytes(memory_mb)) + (memory_default ? " (80 % of this machine's memory)" : "") +
                             "; give fewer campaigns, or raise limits.max_memory_mb.");
  }
}

ResourceLimits ParseResourceLimits(const YamlReader& r) {
  r.AllowKeys({"max_flights", "max_memory_mb", "max_disk_mb", "max_flight_seconds"});
  ResourceLimits l;
  l.max_flights = r.Get<std::int64_t>("max_flights", l.max_flights);
  if (l.max_flights < 1) r.Fail("max_flights", "must be 1 or more, found " + std::to_string(l.max_flights));
  l.max_memory_mb = r.Get<double>("max_memory_mb", l.max_memory_mb);
  if (!std::isfinite(l.max_memory_mb) || l.max_memory_mb < 0.0) {
    r.Fail("max_memory_mb", "must be a number of MB >= 0 (0: 80 % of the machine's memory)");
  }
  l.max_disk_mb = r.Get<double>("max_disk_mb", l.max_disk_mb);
  if (!std::isfinite(l.max_disk_mb) || l.max_disk_mb < 0.0) {
    r.Fail("max_disk_mb", "must be a number of MB >= 0 (0: the free space of the output directory)");
  }
  l.max_flight_seconds = r.Get<double>("max_flight_seconds", l.max_flight_seconds);
  if (!std::isfinite(l.max_flight_seconds) || l.max_flight_seconds <= 0.0) {
    r.Fail("max_flight_seconds", "must be a number of seconds > 0");
  }
  return l;
}

}  // namespace vodoe::doe
