#include "results/journal_line.h"

#include <cstdio>

#include <boost/crc.hpp>

namespace vodoe::results {
namespace {

constexpr std::string_view kTag = "crc32:";
constexpr std::size_t kDigits = 8;

std::string Hex(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "%08x", static_cast<unsigned>(v));
  return text;
}

}  // namespace

std::uint32_t JournalChecksum(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

std::string FrameJournalLine(std::string_view payload) {
  std::string line;
  line.reserve(payload.size() + 1 + kTag.size() + kDigits);
  line.append(payload);
  line += '\t';
  line.append(kTag);
  line += Hex(JournalChecksum(payload));
  return line;
}

JournalLineFrame UnframeJournalLine(std::string_view line) {
  JournalLineFrame f;
  const std::size_t tab = line.rfind('\t');
  if (tab == std::string_view::npos) {
    f.state = JournalLineState::kUnframed;
    f.payload = line;
    return f;
  }
  f.payload = line.substr(0, tab);
  const std::string_view trailer = line.substr(tab + 1);
  if (trailer.size() != kTag.size() + kDigits || trailer.substr(0, kTag.size()) != kTag) {
    f.state = JournalLineState::kMalformed;
    return f;
  }
  std::uint32_t stored = 0;
  for (char c : trailer.substr(kTag.size())) {
    int digit = -1;
    if (c >= '0' && c <= '9') digit = c - '0';
    if (c >= 'a' && c <= 'f') digit = c - 'a' + 10;
    if (digit < 0) {
      f.state = JournalLineState::kMalformed;
      return f;
    }
    stored = (stored << 4) | static_cast<std::uint32_t>(digit);
  }
  f.stored = stored;
  f.computed = JournalChecksum(f.payload);
  f.state = f.stored == f.computed ? JournalLineState::kVerified : JournalLineState::kMismatch;
  return f;
}

std::string DescribeJournalLineDamage(const JournalLineFrame& frame) {
  switch (frame.state) {
    case JournalLineState::kMismatch:
      return "the line's checksum (crc32 " + Hex(frame.stored) + ") does not match its content (crc32 " +
             Hex(frame.computed) + "): it was changed after it was written";
    case JournalLineState::kMalformed:
      return "the line's checksum field (after its last tab) is not 'crc32:' and 8 hexadecimal digits";
    case JournalLineState::kUnframed:
      return "the line has no checksum, which every line of a version-2 journal has";
    case JournalLineState::kVerified:
      break;
  }
  return "the line is intact";
}

}  // namespace vodoe::results
