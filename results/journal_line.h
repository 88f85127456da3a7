// The framing of one line of the flight journal (results/flight_journal.h): the line's content —
// the header or a flight as JSON — followed by a tab and its CRC-32, so that a changed digit in a
// finished flight (a bit flip on disk, an edited file) is detected on resume instead of becoming
// a result that differs from the uninterrupted run's.
//
//   std::string line = FrameJournalLine(payload);        // payload + "\tcrc32:1a2b3c4d"
//   JournalLineFrame f = UnframeJournalLine(line);
//   if (f.state == JournalLineState::kVerified) Parse(f.payload);
//
// The frame is a wrapper around the content and knows nothing of its fields: the payload is any
// text without a tab character (JSON escapes tabs inside strings, and nlohmann's compact dump
// writes none between tokens). The checksum is CRC-32 (ISO-HDLC, as zlib and PNG; Boost.CRC's
// crc_32_type) of the payload's bytes, written as 8 lowercase hexadecimal digits.
//
// Journals written before the frame existed (version 1) have bare JSON lines; a line without a
// tab reads as kUnframed, which the journal accepts only in such a journal.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace vodoe::results {

enum class JournalLineState {
  kVerified,   // a frame whose checksum matches the payload
  kUnframed,   // no tab: a line of a version-1 journal (payload = the whole line)
  kMismatch,   // a well-formed frame whose checksum differs from the payload's
  kMalformed,  // a tab, but what follows the last one is not "crc32:" and 8 hex digits
};

struct JournalLineFrame {
  JournalLineState state = JournalLineState::kMalformed;
  std::string_view payload;   // the content (a view into the line given)
  std::uint32_t stored = 0;   // the checksum written on the line (kVerified, kMismatch)
  std::uint32_t computed = 0; // the checksum of the payload (kVerified, kMismatch)
};

// CRC-32 of `bytes`.
std::uint32_t JournalChecksum(std::string_view bytes);

// `payload` with its frame, without the trailing newline.
std::string FrameJournalLine(std::string_view payload);

// Splits a line (without its newline) into payload and checksum and verifies it.
JournalLineFrame UnframeJournalLine(std::string_view line);

// One sentence on a frame that is not kVerified, for "FILE:LINE: …" messages: "the line's
// checksum (crc32 0x…) does not match its content (0x…): it was changed after it was written".
std::string DescribeJournalLineDamage(const JournalLineFrame& frame);

}  // namespace vodoe::results
