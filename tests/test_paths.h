// Where the tests find the source tree, the build tree, the `vodoe` executable and the data of
// tests/fixtures/: one place, so that a missing fixture fails its test naming the path.
//
// The directories are compiled into one small generated file (tests/CMakeLists.txt), not into the
// command line of every test, so that the test objects carry no absolute path and ccache reuses
// them across clones in other folders.
#pragma once

#include <fstream>
#include <string>

namespace vodoe::testing {

// The repository root the tests were configured from (holds tests/fixtures/, docs/, scenarios/).
const char* SourceDir();
// The CMake build tree (e.g. build/release); tests write their scratch files below it.
const char* BuildDir();
// The `vodoe` executable built with the tests.
const char* VodoeBinary();

// SourceDir()/tests/fixtures/RELATIVE, not checked: safe in namespace-scope constants, which run
// before a test can fail cleanly.
std::string FixturePath(const std::string& relative);

// FixturePath(relative), after checking the file exists: throws std::runtime_error naming the full
// path and tests/fixtures/README.md otherwise, which GoogleTest reports as that test's failure.
// Call it inside the test (or a helper the test calls), never at namespace scope.
std::string Fixture(const std::string& relative);

// Opens a file for reading: throws std::runtime_error naming the path when it cannot be opened.
// For fixture paths built from FixturePath, and for any other file a test must read.
std::ifstream OpenForReading(const std::string& path);

}  // namespace vodoe::testing
