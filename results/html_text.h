// Text placed in the sweep and plan pages and the studies sections of the run report: names
// from scenario and results files are escaped, so that a factor called "<b>" or "a & b" prints
// as itself and cannot break the page. (The run report's own escaping, results/report.cc, also
// writes ' as &#39;, which its pages and tests rely on.)
//
//   h << "<td>" << HtmlEscape(factor.name) << "</td>";
#pragma once

#include <string>

namespace vodoe::results {

// &, <, > and " as character references; every other byte as it is.
std::string HtmlEscape(const std::string& text);

}  // namespace vodoe::results
