// The journal of a campaign run in progress: one line per finished flight (its FlightResult as
// JSON, full precision), appended and flushed as each flight ends, after a header line that
// names the run (scenario text hash, seed, campaigns, shard, models). A run that is killed
// loses at most the flights in flight; `vodoe run --resume` reads the journal back, skips what
// it holds and appends the rest. A torn last line (the process died mid-write) is dropped and
// truncated away on reopening; any other damage is an error naming the file and the line.
//
//   FlightJournal journal = FlightJournal::Open("out/results.journal", header, /*resume=*/true);
//   for (const doe::FlightResult& f : journal.Finished()) ...;       // already done
//   journal.Append(result);                                          // thread-safe
//
// File format (UTF-8, one '\n'-terminated line each; every line is its JSON object, a tab and
// "crc32:" with the CRC-32 of the JSON in 8 hex digits — results/journal_line.h):
//   line 1   {"format":"vodoe-journal","version":2,"scenario_name":…,"scenario_hash":…,"seed":…,
//             "campaigns":…,"shard_index":…,"shard_count":…,"analysis":…}
//   line 2…  one FlightResult each (FlightResultToJsonLine), in the order the flights finished;
//            "state_space_truth" (when the flight has a state-space component) and
//            "ident_variants" (the primary's "ident" left out: it is the flight's own) are absent
//            from journals of before and read back empty; so is "notes" (only when not empty:
//            the failures of a user's identification method).
// Doubles are written in the shortest form that reads back to the same bits (nlohmann's
// Grisu2-based dump), so a resumed run is bit-identical to an uninterrupted one; JSON has no
// NaN or infinity, so those are written as the strings "nan", "inf" and "-inf" (a NaN's sign
// and payload are not kept). Eigen matrices are arrays of rows (a matrix with no rows reads
// back as 0×0), complex numbers [re, im], the noise terms objects keyed n, k, t_b, q_b, r, b, f0.
// A thesis flight takes about 6 kB (twice its share of the HDF5 file: decimal text).
//
// Checksums: on resume every line's CRC-32 is checked. A line in the middle whose checksum does
// not match (a changed digit) is refused, naming the file and line, so that no changed result is
// taken for a flown one; a damaged last line is dropped and its flight flown again, as a torn one
// is. A version-1 journal (bare JSON lines, before the checksums) is still resumed: its lines are
// read unchecked and the flights appended to it carry checksums.
//
// Durability: each line is flushed to the operating system as it is appended, which is enough
// for the case resume exists for — the process killed (Ctrl-C, a batch system's time limit, a
// crash): the kernel still writes the page cache out. No fsync is done, so a power loss or a
// kernel crash may lose the last flights or tear a line; resume handles the torn line, and the
// lost flights are flown again.
#pragma once

#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "doe/campaign_result.h"

namespace vodoe::results {

class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a journal belongs to: resuming with a different scenario, seed, campaign count, shard
// or analysis would mix results, so it is refused, naming the field that differs.
struct JournalHeader {
  std::string scenario_name;
  std::uint64_t scenario_hash = 0;  // of the scenario text (FNV-1a 64, HashText)
  std::uint64_t seed = 1;
  int campaigns = 1;
  int shard_index = 0, shard_count = 1;
  std::string analysis;             // a canonical description of the analysis options
};

std::uint64_t HashText(const std::string& text);  // FNV-1a 64

class FlightJournal {
 public:
  // resume = false: creates (truncates) the journal and writes the header line.
  // resume = true: the journal must exist with an equal header; its flights are read back
  // (Finished), a torn last line is truncated away, and Append continues the file. A file
  // holding only the beginning of this run's header line (killed while creating it) is started
  // again.
  // Throws JournalError: a journal that cannot be created, is missing on resume, has another
  // header (naming the field and both values), a damaged line ("FILE:LINE: …") or a flight
  // listed twice.
  static FlightJournal Open(const std::string& path, const JournalHeader& header, bool resume);
  // The same, but each flight read back on resume goes to `visit` with the byte offset of its
  // line (for FlightJournalReader) instead of into Finished(): what a run that streams its
  // results uses, so that resuming does not hold every finished flight.
  using FlightVisitor = std::function<void(const doe::FlightResult& flight, std::uint64_t offset)>;
  static FlightJournal Open(const std::string& path, const JournalHeader& header, bool resume,
                            const FlightVisitor& visit);

  // The flights read back on resume, in file order (empty for a new journal or with a visitor).
  const std::vector<doe::FlightResult>& Finished() const { return finished_; }
  // Appends one line and flushes it to the OS; safe to call from several threads (the JSON is
  // built outside the lock, only the write is serialised). Returns the byte offset of the line.
  // Throws JournalError when the write fails (disk full).
  std::uint64_t Append(const doe::FlightResult& flight);

  const std::string& path() const { return path_; }

  FlightJournal(FlightJournal&&) = default;
  FlightJournal& operator=(FlightJournal&&) = default;

 private:
  FlightJournal() = default;
  std::string path_;
  std::vector<doe::FlightResult> finished_;
  std::ofstream out_;
  std::uint64_t size_ = 0;  // bytes in the file: the offset of the next line
  std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
};

// Reads single flights of a journal back by the byte offsets of their lines (FlightJournal::
// Append's result or Open's visitor): how `vodoe run` writes its results file in (campaign, run)
// order from a journal in the order the flights finished, one batch at a time.
class FlightJournalReader {
 public:
  explicit FlightJournalReader(const std::string& path);  // throws JournalError
  // Throws JournalError naming the journal and the offset when the line is not a flight.
  doe::FlightResult ReadAt(std::uint64_t offset);

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
};

// FlightResult <-> one JSON line, without the trailing newline (also used by tests and tools).
std::string FlightResultToJsonLine(const doe::FlightResult& flight);
doe::FlightResult FlightResultFromJsonLine(const std::string& line);  // throws JournalError

}  // namespace vodoe::results
