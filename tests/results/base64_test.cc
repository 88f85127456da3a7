// Base64Encode against the test vectors of RFC 4648 §10 and on bytes of every value.
#include "results/base64.h"

#include <string>

#include <gtest/gtest.h>

namespace vodoe::results {
namespace {

TEST(Base64Test, Rfc4648TestVectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(Base64Test, HighBytesAndEveryAlphabetCharacter) {
  EXPECT_EQ(Base64Encode(std::string("\x00\xff\xfe", 3)), "AP/+");
  EXPECT_EQ(Base64Encode("\x89PNG\r\n\x1a\n"), "iVBORw0KGgo=");
  // The 64 six-bit values 0..63 in order are the whole alphabet: 48 bytes 00 10 83 10 51 87 …
  std::string bytes;
  for (int v = 0; v < 64; v += 4) {
    const unsigned group = static_cast<unsigned>(v) << 18 | static_cast<unsigned>(v + 1) << 12 |
                           static_cast<unsigned>(v + 2) << 6 | static_cast<unsigned>(v + 3);
    bytes += static_cast<char>(group >> 16 & 0xff);
    bytes += static_cast<char>(group >> 8 & 0xff);
    bytes += static_cast<char>(group & 0xff);
  }
  EXPECT_EQ(Base64Encode(bytes), "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/");
}

}  // namespace
}  // namespace vodoe::results
