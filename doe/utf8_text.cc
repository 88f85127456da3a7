#include "doe/utf8_text.h"

#include <cstdint>
#include <cstdio>

namespace vodoe::doe {

std::size_t FirstNonUtf8Byte(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    if (c < 0x80) {  // ASCII, the common case, one byte at a time
      ++i;
      continue;
    }
    std::size_t length = 0;
    std::uint32_t low = 0;  // smallest code point of that length (to refuse overlong forms)
    std::uint32_t code = 0;
    if ((c & 0xE0) == 0xC0) {
      length = 2, low = 0x80, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3, low = 0x800, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4, low = 0x10000, code = c & 0x07;
    }
    bool ok = length > 0 && i + length <= n;
    for (std::size_t k = 1; ok && k < length; ++k) {
      ok = (s[i + k] & 0xC0) == 0x80;
      code = (code << 6) | (s[i + k] & 0x3F);
    }
    ok = ok && code >= low && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF);
    if (!ok) return i;
    i += length;
  }
  return std::string_view::npos;
}

std::string ByteName(char byte) {
  char name[8];
  std::snprintf(name, sizeof name, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(byte)));
  return name;
}

}  // namespace vodoe::doe
