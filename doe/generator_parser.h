// Reading the generator and block-word strings of a scenario: "E = ABC", "F = -ABCD",
// "light = height*tav*yf", block words "ABCD" or "height*tav".
#pragma once

#include <string>
#include <vector>

#include "doe/factor.h"
#include "doe/fractional_factorial.h"

namespace vodoe::doe {

// Parses `design.generators`; throws std::invalid_argument naming the generator and the
// unknown factor or letter.
std::vector<Generator> ParseGenerators(const std::vector<std::string>& texts, const std::vector<Factor>& factors);

// Parses one word: letters ("ABC") or factor names joined by '*' ("height*tav"); a leading
// sign is returned in `sign` when it is not null (otherwise a sign is an error).
Word ParseWord(const std::string& text, const std::vector<Factor>& factors, const std::string& where,
               int* sign = nullptr);

}  // namespace vodoe::doe
