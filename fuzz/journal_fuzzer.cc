// libFuzzer harness of the journal reader (results/flight_journal.h): every line of the input
// through the checksum frame (results/journal_line.h) and FlightResultFromJsonLine, and the whole
// input as a journal file reopened with --resume (FlightJournal::Open) against the header of the
// seed journal (version 3, every line with its checksum). Any input must either read or be
// refused with a JournalError; anything else is a finding, and so is a frame that reads back
// other than it was written (FrameJournalLine then UnframeJournalLine of each line). See
// fuzz/README.md.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "results/flight_journal.h"
#include "results/journal_line.h"

namespace {

// The header of the seed journal (tests/fixtures/journal/small.journal), read once: inputs
// mutated from it keep a matching header line and so reach the flight lines behind it.
vodoe::results::JournalHeader& SeedHeader() {
  static vodoe::results::JournalHeader header;
  return header;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::ifstream in(VODOE_FUZZ_JOURNAL_SEED);
  std::string line;
  std::getline(in, line);
  const nlohmann::json j = nlohmann::json::parse(vodoe::results::UnframeJournalLine(line).payload);  // JSON\tcrc32:…
  vodoe::results::JournalHeader& h = SeedHeader();
  h.scenario_name = j.at("scenario_name").get<std::string>();
  h.scenario_hash = j.at("scenario_hash").get<std::uint64_t>();
  h.seed = j.at("seed").get<std::uint64_t>();
  h.campaigns = j.at("campaigns").get<int>();
  h.shard_index = j.at("shard_index").get<int>();
  h.shard_count = j.at("shard_count").get<int>();
  h.analysis = j.at("analysis").get<std::string>();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    const vodoe::results::JournalLineFrame frame = vodoe::results::UnframeJournalLine(line);
    try {
      (void)vodoe::results::FlightResultFromJsonLine(std::string(frame.payload));
    } catch (const vodoe::results::JournalError&) {
    }
    if (line.find('\t') == std::string::npos) {
      const std::string framed = vodoe::results::FrameJournalLine(line);  // the frame views into it
      const vodoe::results::JournalLineFrame again = vodoe::results::UnframeJournalLine(framed);
      if (again.state != vodoe::results::JournalLineState::kVerified || again.payload != line) std::abort();
    }
    begin = end + 1;
  }
  static const std::string path = "/tmp/vodoe-journal-fuzz-" + std::to_string(::getpid()) + ".journal";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  try {
    (void)vodoe::results::FlightJournal::Open(path, SeedHeader(), /*resume=*/true);
  } catch (const vodoe::results::JournalError&) {
  }
  return 0;
}
