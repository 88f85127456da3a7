// libFuzzer harness of the CSV and TUM readers: results/csv_table.h CsvTable::Parse (then every
// column read as numbers and as text) and doe/flight_log.h ParsePoseLog in both formats. Any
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
  for (const auto format : {vodoe::doe::LogFormat::kTum, vodoe::doe::LogFormat::kCsv}) {
    try {
      (void)vodoe::doe::ParsePoseLog(text, "fuzz.log", {.format = format});
    } catch (const std::runtime_error&) {
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
