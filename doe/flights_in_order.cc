#include "doe/flights_in_order.h"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vodoe::doe {

std::size_t FlyInOrderBatch(int threads) {
  // Four flights a thread: enough that a slow flight does not idle the others for long.
  return static_cast<std::size_t>(std::max(16, 4 * (threads > 0 ? threads : omp_get_max_threads())));
}

void FlyInOrder(const Design& design, const std::vector<FlightUnit>& units, int threads,
                const std::function<sim::FlightRecord(const FlightUnit&)>& fly,
                const std::function<void(const FlightUnit&, const sim::FlightRecord&)>& on_record) {
  const int team = threads > 0 ? threads : omp_get_max_threads();
  const std::size_t batch = FlyInOrderBatch(team);
  for (std::size_t first = 0; first < units.size(); first += batch) {
    const std::size_t count = std::min(batch, units.size() - first);
    std::vector<sim::FlightRecord> records(count);
    std::vector<std::string> errors(count);
#pragma omp parallel for schedule(dynamic) num_threads(team)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i) {
      const auto k = static_cast<std::size_t>(i);
      try {
        records[k] = fly(units[first + k]);
      } catch (const std::exception& e) {
        errors[k] = e.what();
      }
    }
    for (std::size_t k = 0; k < count; ++k) {
      const FlightUnit& u = units[first + k];
      if (!errors[k].empty()) {
        throw std::runtime_error("Run " + std::to_string(design.runs.at(static_cast<std::size_t>(u.run_index)).run) +
                                 " of campaign " + std::to_string(u.campaign) + ": " + errors[k]);
      }
      on_record(u, records[k]);
      records[k] = sim::FlightRecord{};
    }
  }
}

}  // namespace vodoe::doe
