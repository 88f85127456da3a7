// Base64 encoding (RFC 4648 §4, with `=` padding) of bytes, for embedding figures in an HTML
// page as data: URIs (RFC 2397): `"data:image/png;base64," + Base64Encode(png_bytes)`.
#pragma once

#include <string>
#include <string_view>

namespace vodoe::results {

// The base64 text of `bytes`: 4 characters per 3 bytes, the last group padded with `=`.
std::string Base64Encode(std::string_view bytes);

}  // namespace vodoe::results
