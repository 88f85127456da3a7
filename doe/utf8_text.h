// UTF-8 validation of text read from users' files (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF): the scenario and manifest readers and the CSV tables refuse a byte
// that is not UTF-8 where it is read, naming its place, instead of failing later inside the
// JSON writer ("[json.exception.type_error.316] invalid UTF-8 byte") with no place at all.
//
//   const std::size_t bad = FirstNonUtf8Byte(text);
//   if (bad != std::string_view::npos) … ByteName(text[bad]) …   // "0xE9"
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace vodoe::doe {

// The offset of the first byte of `text` that does not start a valid UTF-8 sequence (or starts
// one that is cut short, overlong, a surrogate or beyond U+10FFFF); npos when all is UTF-8.
std::size_t FirstNonUtf8Byte(std::string_view text);

// "0xE9": a byte as messages name it.
std::string ByteName(char byte);

}  // namespace vodoe::doe
