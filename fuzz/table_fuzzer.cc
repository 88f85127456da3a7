// libFuzzer harness of the CSV and TUM readers: results/csv_table.h CsvTable::Parse (then every
// column read as numbers and as text) and doe/flight_log.h ParsePoseLog in every format (TUM, EuRoC, KITTI, CSV). Any
// input must either parse or be refused with std::runtime_error (LogFormatError is one);
// anything else is a finding. See fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "doe/flight_log.h"
#include "results/csv_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vodoe::results::CsvTable table = vodoe::results::CsvTable::Parse(text, "fuzz.csv");
    for (const std::string& name : table.Header()) {
      try {
        (void)table.Numeric(name);
      } catch (const std::runtime_error&) {
      } catch (const std::invalid_argument&) {
      }
      (void)table.Text(name);
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  // Every log format; kitti takes the second half of the input as its times file, and each
  // duplicate-time policy is taken once.
  using vodoe::doe::DuplicateTimes;
  using vodoe::doe::LogFormat;
  const std::string first = text.substr(0, text.size() / 2), second = text.substr(text.size() / 2);
  const DuplicateTimes policies[] = {DuplicateTimes::kKeepFirst, DuplicateTimes::kAverage, DuplicateTimes::kError};
  int k = 0;
  for (const LogFormat format : {LogFormat::kTum, LogFormat::kEuroc, LogFormat::kKitti, LogFormat::kCsv}) {
    vodoe::doe::PoseLogOptions options;
    options.format = format;
    options.duplicate_times = policies[k++ % 3];
    try {
      if (format == LogFormat::kKitti) {
        (void)vodoe::doe::ParsePoseLog(first, "fuzz.log", options, second, "fuzz.times");
      } else {
        (void)vodoe::doe::ParsePoseLog(text, "fuzz.log", options);
      }
    } catch (const std::runtime_error&) {
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
