// A 2^k factorial of qualitative factors A, B, C, … at levels "lo"/"hi", `reps` runs per cell in
// standard order (cell c has factor f at "hi" when bit f of c is set): the design of the
// resampling tests' known-truth checks (permutation_anova_test.cc, wild_bootstrap_anova_test.cc).
#pragma once

#include <string>
#include <vector>

#include "estimation/linear_model/factorial_data.h"

namespace vodoe::estimation::testing {

inline FactorialData Factorial2k(int k, int reps) {
  FactorialData data;
  const int cells = 1 << k;
  for (int f = 0; f < k; ++f) {
    std::vector<std::string> labels;
    for (int c = 0; c < cells; ++c) {
      for (int r = 0; r < reps; ++r) labels.push_back((c >> f) & 1 ? "hi" : "lo");
    }
    data.AddQualitative(std::string(1, static_cast<char>('A' + f)), labels);
  }
  return data;
}

}  // namespace vodoe::estimation::testing
