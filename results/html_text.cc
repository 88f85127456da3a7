#include "results/html_text.h"

namespace vodoe::results {

std::string HtmlEscape(const std::string& text, Apostrophe apostrophe) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'':
        if (apostrophe == Apostrophe::kEscape) {
          out += "&#39;";
        } else {
          out += c;
        }
        break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace vodoe::results
