// The checksum frame of a journal line (results/journal_line.h).
#include "results/journal_line.h"

#include <string>

#include <gtest/gtest.h>

namespace vodoe::results {
namespace {

TEST(JournalLine, ChecksumIsCrc32OfTheStandardCheckValue) {
  // The check value of CRC-32/ISO-HDLC (zlib, PNG): crc("123456789") = 0xCBF43926.
  EXPECT_EQ(JournalChecksum("123456789"), 0xCBF43926u);
  EXPECT_EQ(JournalChecksum(""), 0u);
}

TEST(JournalLine, FrameRoundTripsAndIsVerified) {
  const std::string payload = R"({"campaign":0,"run":1,"status":"completed","tracking_rms":0.0123})";
  const std::string line = FrameJournalLine(payload);
  EXPECT_EQ(line, payload + "\tcrc32:" + [&] {
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", JournalChecksum(payload));
    return std::string(hex);
  }());
  const JournalLineFrame f = UnframeJournalLine(line);
  EXPECT_EQ(f.state, JournalLineState::kVerified);
  EXPECT_EQ(f.payload, payload);
  EXPECT_EQ(f.stored, f.computed);
}

TEST(JournalLine, EveryChangedCharacterOfThePayloadIsDetected) {
  const std::string payload = R"({"status":"completed","tracking_rms":0.0123,"vo_samples":1500})";
  const std::string line = FrameJournalLine(payload);
  for (std::size_t i = 0; i < payload.size(); ++i) {
    std::string damaged = line;
    damaged[i] = damaged[i] == '1' ? '2' : '1';
    const JournalLineFrame f = UnframeJournalLine(damaged);
    EXPECT_EQ(f.state, JournalLineState::kMismatch) << i;
    EXPECT_NE(DescribeJournalLineDamage(f).find("does not match its content"), std::string::npos);
  }
}

TEST(JournalLine, DamagedTrailersAndBareLinesAreTold) {
  const std::string line = FrameJournalLine("{}");
  EXPECT_EQ(UnframeJournalLine(line.substr(0, line.size() - 1)).state, JournalLineState::kMalformed);
  EXPECT_EQ(UnframeJournalLine("{}\tcrc32:0000000g").state, JournalLineState::kMalformed);
  EXPECT_EQ(UnframeJournalLine("{}\tcrc64:00000000").state, JournalLineState::kMalformed);
  EXPECT_EQ(UnframeJournalLine("{}\tcrc32:ABCDEF01").state, JournalLineState::kMalformed);  // lowercase only
  EXPECT_EQ(UnframeJournalLine("{}\t").state, JournalLineState::kMalformed);
  const JournalLineFrame bare = UnframeJournalLine("{\"campaign\":0}");
  EXPECT_EQ(bare.state, JournalLineState::kUnframed);
  EXPECT_EQ(bare.payload, "{\"campaign\":0}");
  EXPECT_EQ(UnframeJournalLine("").state, JournalLineState::kUnframed);
}

}  // namespace
}  // namespace vodoe::results
