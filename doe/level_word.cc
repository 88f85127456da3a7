#include "doe/level_word.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace vodoe::doe {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

std::string Lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The decimal grammar of kNumber; `nonzero` is set when any mantissa digit is not 0 (to tell an
// underflow to 0 from a written zero).
bool IsDecimal(const std::string& s, bool& nonzero) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  nonzero = false;
  for (; i < s.size() && IsDigit(s[i]); ++i, ++digits) nonzero = nonzero || s[i] != '0';
  if (i < s.size() && s[i] == '.') {
    for (++i; i < s.size() && IsDigit(s[i]); ++i, ++digits) nonzero = nonzero || s[i] != '0';
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    for (; i < s.size() && IsDigit(s[i]); ++i) ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == s.size();
}

bool IsNonFiniteWord(const std::string& s) {
  std::string w = Lower(s);
  if (!w.empty() && (w[0] == '+' || w[0] == '-')) w.erase(0, 1);
  if (!w.empty() && w[0] == '.') w.erase(0, 1);  // YAML's .nan, .inf
  // strtod also reads "nan(chars)", a NaN with a payload.
  const bool nan_payload = w.size() >= 5 && w.compare(0, 4, "nan(") == 0 && w.back() == ')' &&
                           w.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_", 4) == w.size() - 1;
  return w == "nan" || w == "inf" || w == "infinity" || nan_payload;
}

// 0x…, 0o…, 0b… (after an optional sign) with at least one digit of the base after the prefix
// (hex floats' 'p' exponent and '.' allowed), or a decimal number with '_' or '\'' separators.
bool IsOtherNotation(const std::string& s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  if (s.size() >= i + 3 && s[i] == '0') {
    const char base = static_cast<char>(std::tolower(static_cast<unsigned char>(s[i + 1])));
    const std::string rest = Lower(s.substr(i + 2));
    auto all_of = [&](const std::string& allowed) {
      return rest.find_first_not_of(allowed) == std::string::npos && rest.find_first_not_of("._p+-") != std::string::npos;
    };
    if (base == 'x') return all_of("0123456789abcdef._p+-");
    if (base == 'o') return all_of("01234567_");
    if (base == 'b') return all_of("01_");
  }
  if (s.find('_') == std::string::npos && s.find('\'') == std::string::npos) return false;
  // Separators go between digits, as YAML 1.1 reads them (1_000, 1__0, 1_): a run of them must
  // follow a digit, so "_-1E2" or "-_1" is a name, not a separated number (the fuzzer's finding:
  // "_-1E2" was another notation while "-_-1E2" was a name).
  std::string plain;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    const bool separator = c == '_' || c == '\'';
    if (separator && (k == 0 || !(IsDigit(s[k - 1]) || s[k - 1] == '_' || s[k - 1] == '\''))) return false;
    if (!separator) plain += c;
  }
  bool nonzero = false;
  return IsDecimal(plain, nonzero);
}

}  // namespace

LevelWord ClassifyLevelWord(const std::string& word) {
  LevelWord w;
  bool nonzero = false;
  if (IsDecimal(word, nonzero)) {
    errno = 0;
    const double v = std::strtod(word.c_str(), nullptr);
    if (!std::isfinite(v) || (errno == ERANGE && v == 0.0 && nonzero)) {
      w.kind = LevelWordKind::kOutOfRange;
    } else {
      // A result that is subnormal but not zero (1e-310, ERANGE on glibc) is still the number
      // written, to the precision a double has there.
      w.kind = LevelWordKind::kNumber;
      w.value = v;
    }
    return w;
  }
  if (IsNonFiniteWord(word)) {
    w.kind = LevelWordKind::kNonFinite;
  } else if (IsOtherNotation(word)) {
    w.kind = LevelWordKind::kOtherNotation;
  }
  return w;
}

std::string DescribeLevelWordKind(LevelWordKind kind) {
  switch (kind) {
    case LevelWordKind::kNonFinite:
      return "reads as a number that is not finite (NaN or infinite)";
    case LevelWordKind::kOutOfRange:
      return "reads as a number beyond the range of a double";
    case LevelWordKind::kOtherNotation:
      return "reads as a number in hex, octal or binary or with digit separators, which vodoe does not take as a level "
             "value";
    case LevelWordKind::kNumber:
      return "is a number";
    case LevelWordKind::kName:
      break;
  }
  return "is a name";
}

}  // namespace vodoe::doe
