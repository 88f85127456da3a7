// The checks behind the fixture paths of test_paths.h (the directories themselves are in the
// generated test_paths_generated.cc).
#include "test_paths.h"

#include <filesystem>
#include <stdexcept>

namespace vodoe::testing {

std::string FixturePath(const std::string& relative) {
  return std::string(SourceDir()) + "/tests/fixtures/" + relative;
}

std::string Fixture(const std::string& relative) {
  const std::string path = FixturePath(relative);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": test fixture not found (tests/fixtures/README.md lists every fixture and its source).");
  }
  return path;
}

std::ifstream OpenForReading(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the file for reading.");
  return in;
}

}  // namespace vodoe::testing
