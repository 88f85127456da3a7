// Text placed in the HTML pages — the run report, its studies sections, the sweep and plan
// pages: names from scenario and results files are escaped, so that a factor called "<b>" or
// "a & b" prints as itself and cannot break the page. The run report (results/report.cc) also
// writes ' as &#39;, which its pages and tests rely on; the other pages keep it.
//
//   h << "<td>" << HtmlEscape(factor.name) << "</td>";
#pragma once

#include <string>

namespace vodoe::results {

enum class Apostrophe { kKeep, kEscape };

// &, <, > and " (and with Apostrophe::kEscape ') as character references; every other byte as it is.
std::string HtmlEscape(const std::string& text, Apostrophe apostrophe = Apostrophe::kKeep);

}  // namespace vodoe::results
