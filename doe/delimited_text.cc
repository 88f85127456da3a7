#include "doe/delimited_text.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vodoe::doe {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view Trim(const char* b, const char* e) {
  while (b < e && IsBlank(*b)) ++b;
  while (e > b && IsBlank(e[-1])) --e;
  return {b, static_cast<std::size_t>(e - b)};
}

// A field: trimmed, and one surrounding pair of double quotes removed.
std::string_view Clean(const char* b, const char* e) {
  std::string_view f = Trim(b, e);
  if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
  return f;
}

}  // namespace

DelimitedReader DelimitedReader::Open(const std::string& path, const DelimitedReaderOptions& options) {
  DelimitedReader r;
  r.source_name_ = path;
  r.options_ = options;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    throw TextInputError(path + ": cannot open the " + options.what + " for reading (" + std::strerror(error) +
                         "); check the path.");
  }
  r.fd_ = fd;  // closed by the destructor from here on
  struct stat st {};
  if (::fstat(fd, &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      throw TextInputError(path + ": is a directory, not a " + options.what + "; give the path of a file.");
    }
    if (S_ISREG(st.st_mode)) r.size_hint_ = static_cast<std::uint64_t>(st.st_size);
  }
#if defined(POSIX_FADV_SEQUENTIAL)
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
  r.capacity_ = std::max<std::size_t>(options.block_bytes, 4096);
  r.buffer_ = std::make_unique_for_overwrite<char[]>(r.capacity_);
  r.begin_ = r.end_ = r.buffer_.get();
  return r;
}

DelimitedReader DelimitedReader::FromText(std::string_view text, std::string source_name,
                                          const DelimitedReaderOptions& options) {
  DelimitedReader r;
  r.source_name_ = std::move(source_name);
  r.options_ = options;
  r.begin_ = text.data();
  r.end_ = text.data() + text.size();
  r.eof_ = true;
  r.size_hint_ = text.size();
  r.nul_ = static_cast<const char*>(std::memchr(r.begin_, '\0', text.size()));
  return r;
}

DelimitedReader::DelimitedReader(DelimitedReader&& o) noexcept { *this = std::move(o); }

DelimitedReader& DelimitedReader::operator=(DelimitedReader&& o) noexcept {
  if (this == &o) return *this;
  if (fd_ >= 0) ::close(fd_);
  source_name_ = std::move(o.source_name_);
  options_ = std::move(o.options_);
  fd_ = std::exchange(o.fd_, -1);
  buffer_ = std::move(o.buffer_);
  capacity_ = o.capacity_;
  begin_ = o.begin_;
  end_ = o.end_;
  eof_ = o.eof_;
  at_start_ = o.at_start_;
  nul_ = o.nul_;
  line_number_ = o.line_number_;
  size_hint_ = o.size_hint_;
  consumed_ = o.consumed_;
  return *this;
}

DelimitedReader::~DelimitedReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool DelimitedReader::Fill() {
  if (eof_ || fd_ < 0) return false;
  const std::size_t remaining = static_cast<std::size_t>(end_ - begin_);
  const std::size_t block = std::max<std::size_t>(options_.block_bytes, 4096);
  char* base = buffer_.get();
  if (capacity_ - remaining < block) {  // a long line: grow (bounded by max_line_bytes + a block)
    const std::size_t capacity = remaining + block;
    auto grown = std::make_unique_for_overwrite<char[]>(capacity);
    std::memcpy(grown.get(), begin_, remaining);
    if (nul_ != nullptr) nul_ = grown.get() + (nul_ - begin_);
    buffer_ = std::move(grown);
    capacity_ = capacity;
    base = buffer_.get();
  } else if (begin_ != base) {
    std::memmove(base, begin_, remaining);
    if (nul_ != nullptr) nul_ = base + (nul_ - begin_);
  }
  begin_ = base;
  end_ = base + remaining;
  for (;;) {
    const ssize_t got = ::read(fd_, base + remaining, capacity_ - remaining);
    if (got > 0) {
      if (nul_ == nullptr) nul_ = static_cast<const char*>(std::memchr(end_, '\0', static_cast<std::size_t>(got)));
      end_ += got;
      return true;
    }
    if (got == 0) {
      eof_ = true;
      return false;
    }
    if (errno == EINTR) continue;
    const int error = errno;
    throw TextInputError(source_name_ + ": reading the " + options_.what + " failed after " +
                         std::to_string(consumed_ + remaining) + " bytes (" + std::strerror(error) + ").");
  }
}

void DelimitedReader::FailNul(const char* line_begin, std::size_t line_number) const {
  throw TextInputError(source_name_ + ":" + std::to_string(line_number) + ":" +
                       std::to_string(nul_ - line_begin + 1) + ": the " + options_.what +
                       " holds a NUL byte, so it is not text (a binary or damaged file?); give a text file.");
}

bool DelimitedReader::Next(TextLine& line) {
  for (;;) {
    if (at_start_) {
      while (end_ - begin_ < 3 && Fill()) {
      }
      if (end_ - begin_ >= 3 && std::memcmp(begin_, "\xEF\xBB\xBF", 3) == 0) {  // UTF-8 byte-order mark
        begin_ += 3;
        consumed_ += 3;
      }
      at_start_ = false;
    }
    std::size_t searched = 0;
    const char* newline = nullptr;
    for (;;) {
      const std::size_t available = static_cast<std::size_t>(end_ - begin_);
      newline = static_cast<const char*>(std::memchr(begin_ + searched, '\n', available - searched));
      // A NUL byte ahead with no line end before it lies on this line: fail without reading on.
      if (newline != nullptr || available > options_.max_line_bytes || nul_ != nullptr) break;
      searched = available;
      if (!Fill()) break;
    }
    if (newline == nullptr && begin_ == end_) return false;
    const char* stop = newline != nullptr ? newline : end_;
    ++line_number_;
    if (nul_ != nullptr && nul_ < stop) FailNul(begin_, line_number_);
    if (static_cast<std::size_t>(stop - begin_) > options_.max_line_bytes) {
      throw TextInputError(source_name_ + ":" + std::to_string(line_number_) + ": the line is longer than " +
                           std::to_string(options_.max_line_bytes) + " bytes, so this is not a " + options_.what +
                           " of text lines (a binary or damaged file?).");
    }
    const std::string_view text = Trim(begin_, stop);
    const std::size_t column = static_cast<std::size_t>(text.data() - begin_) + 1;
    consumed_ += static_cast<std::uint64_t>(stop - begin_) + (newline != nullptr ? 1 : 0);
    begin_ = newline != nullptr ? newline + 1 : end_;
    if (!options_.keep_every_line && (text.empty() || text.front() == '#')) continue;
    line.text = text;
    line.number = line_number_;
    line.column = column;
    return true;
  }
}

FieldSeparator DetectSeparator(std::string_view header_line) {
  if (header_line.find(',') != std::string_view::npos) return FieldSeparator::kComma;
  if (header_line.find('\t') != std::string_view::npos) return FieldSeparator::kTab;
  return FieldSeparator::kBlanks;
}

void SplitFields(std::string_view line, FieldSeparator separator, std::vector<std::string_view>& fields) {
  fields.clear();
  const char* p = line.data();
  const char* const e = p + line.size();
  if (separator == FieldSeparator::kComma || separator == FieldSeparator::kTab) {
    const char sep = separator == FieldSeparator::kComma ? ',' : '\t';
    if (std::memchr(p, '"', line.size()) == nullptr) {
      for (;;) {
        const char* q = static_cast<const char*>(std::memchr(p, sep, static_cast<std::size_t>(e - p)));
        fields.push_back(Clean(p, q != nullptr ? q : e));
        if (q == nullptr) return;
        p = q + 1;
      }
    }
    bool quoted = false;
    const char* start = p;
    for (const char* s = p; s < e; ++s) {
      if (*s == '"') {
        quoted = !quoted;
      } else if (*s == sep && !quoted) {
        fields.push_back(Clean(start, s));
        start = s + 1;
      }
    }
    fields.push_back(Clean(start, e));
    return;
  }
  const bool comma = separator == FieldSeparator::kBlanksOrComma;
  auto is_sep = [comma](char c) { return c == ' ' || c == '\t' || c == '\r' || (comma && c == ','); };
  while (p < e) {
    while (p < e && is_sep(*p)) ++p;
    if (p == e) break;
    const char* start = p;
    while (p < e && !is_sep(*p)) ++p;
    std::string_view f(start, static_cast<std::size_t>(p - start));
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
    fields.push_back(f);
  }
}

NumberParse ParseNumber(std::string_view field, double& value) {
  const char* b = field.data();
  const char* const e = b + field.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '-' || *b == '+')) return NumberParse::kNotANumber;
  }
  if (b == e) return NumberParse::kNotANumber;
  const auto [ptr, ec] = std::from_chars(b, e, value);
  if (ec == std::errc::result_out_of_range && ptr == e) return NumberParse::kOutOfRange;
  if (ec != std::errc() || ptr != e) return NumberParse::kNotANumber;
  return NumberParse::kOk;
}

}  // namespace vodoe::doe
