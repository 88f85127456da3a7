// Reads a Stable32 result table of tests/fixtures/stable32/ (columns
// `AF Tau # Alpha MinSigma Sigma MaxSigma`, `#` comment header) for the Allan-variance tests.
#pragma once

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_paths.h"

namespace vodoe::estimation {

struct StableRow {
  std::int64_t af = 0;  // averaging factor m
  std::int64_t n = 0;   // number of terms Stable32 used
  int alpha = 0;        // Stable32's noise exponent
  double min_sigma = 0, sigma = 0, max_sigma = 0;
};

inline std::vector<StableRow> ReadStable32(const std::string& path) {
  std::ifstream in = vodoe::testing::OpenForReading(path);
  std::string line;
  std::vector<StableRow> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    StableRow r;
    double tau = 0.0;
    f >> r.af >> tau >> r.n >> r.alpha >> r.min_sigma >> r.sigma >> r.max_sigma;
    if (f) rows.push_back(r);
  }
  return rows;
}

}  // namespace vodoe::estimation
