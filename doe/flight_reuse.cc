#include "doe/flight_reuse.h"

namespace vodoe::doe {

std::uint32_t ReuseBase(const FlightReuseSettings& settings, std::uint32_t replicate) {
  if (settings.block <= 0) return 0;
  const auto block = static_cast<std::uint32_t>(settings.block);
  return replicate - replicate % block;
}

SharedFlightPaths::SharedFlightPaths(const sim::FlightOptions& options, const FlightReuseSettings& settings)
    : options_(options), settings_(settings) {
  options_.record_mocap = false;
}

std::shared_ptr<const sim::FlightRecord> SharedFlightPaths::PathOf(const sim::FlightSpec& spec) {
  return PathOf(spec, options_, -1);
}

std::shared_ptr<const sim::FlightRecord> SharedFlightPaths::PathOf(const sim::FlightSpec& spec,
                                                                   const sim::FlightOptions& options, int settings) {
  const std::uint32_t dp = spec.key.design_point;
  const std::uint32_t base = ReuseBase(settings_, spec.key.replicate);
  std::shared_ptr<Entry> entry;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<Entry>& slot = entries_[{dp, settings, base}];
    if (!slot) slot = std::make_shared<Entry>();
    entry = slot;
    // Drop this design point's paths two or more blocks behind: flights run in (campaign, run)
    // order, so they are not asked for again (if they are, e.g. by a resume with holes, they are
    // flown again, to the same bits).
    if (settings_.block > 0) {
      const std::uint64_t reach = 2ull * static_cast<std::uint64_t>(settings_.block);
      for (auto it = entries_.lower_bound({dp, settings, 0});
           it != entries_.end() && std::get<0>(it->first) == dp && std::get<1>(it->first) == settings;) {
        if (static_cast<std::uint64_t>(std::get<2>(it->first)) + reach <= base) {
          it = entries_.erase(it);
        } else {
          ++it;
        }
      }
    }
  }
  std::call_once(entry->once, [&] {
    sim::FlightSpec base_spec = spec;
    base_spec.key.replicate = base;
    sim::FlightOptions flown = options;
    flown.record_mocap = false;
    entry->path = std::make_shared<const sim::FlightRecord>(sim::SimulateFlightPath(base_spec, flown));
    const std::lock_guard<std::mutex> lock(mutex_);
    ++flown_;
  });
  return entry->path;
}

long long SharedFlightPaths::Flown() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return flown_;
}

}  // namespace vodoe::doe
