#include "doe/factor.h"

#include <stdexcept>
#include <string>

namespace vodoe::doe {

char FactorLetter(int index) {
  if (index >= 0 && index < 26) return static_cast<char>('A' + index);
  if (index >= 26 && index < 52) return static_cast<char>('a' + index - 26);
  throw std::invalid_argument("factor " + std::to_string(index + 1) +
                              " has no letter: at most 52 factors can be named in generators");
}

}  // namespace vodoe::doe
