#include "results/report_studies.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "doe/identification_bias.h"

namespace vodoe::results {
namespace {

std::string Num(double v) {
  if (std::isnan(v)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string Td(const std::string& text, bool left = false) {
  return left ? "<td class=\"text\">" + text + "</td>" : "<td>" + text + "</td>";
}

}  // namespace

std::string IdentificationTruthSection(const doe::CampaignResults& results) {
  std::ostringstream h;
  h << "<section id=\"ident-truth\"><h2>Identified models against the true dynamics</h2>\n";
  const std::vector<doe::BiasRow> rows = doe::IdentificationBias(results);
  if (rows.empty()) {
    h << "<p>No flight has a known state-space truth: the identified models are compared with the generator's "
         "dynamics only when the scenario's VO error is the state-space component alone "
         "(<code>error_model.components: [state_space]</code>).</p></section>\n";
    return h.str();
  }
  h << "<p class=\"note\">Every identification (analysis.ident.methods × inputs) of the completed flights against "
       "the generator's (A, B, C, K, Σe) at the flight's TAV, seen from the identification's input, in "
       "state-basis-free terms: |eig A| sorted decreasing, the relative H2 error of the input channel G and of the "
       "noise channel H = (C(zI−A)⁻¹K + I)Σe^½, the largest relative error of G(e^{jω}) up to Nyquist, and the "
       "characteristics against those of the true matrices. Pooled over cells; the per-cell rows are in "
       "<code>vodoe export --table bias</code>. The relative errors have truth 0: their mean is the bias.</p>\n"
    << "<table><tr><th class=\"text\">method</th><th class=\"text\">input</th><th class=\"text\">quantity</th>"
       "<th>flights</th><th>truth</th><th>mean</th><th>bias</th><th>sd</th><th>RMSE</th></tr>\n";
  std::map<std::pair<std::string, std::string>, double> h2;  // (method, input) -> mean rel_h2_error
  for (const doe::BiasRow& r : rows) {
    if (r.cell >= 0) continue;
    h << "<tr>" << Td(r.method, true) << Td(r.input, true) << Td(r.quantity, true) << Td(std::to_string(r.n))
      << Td(Num(r.truth)) << Td(Num(r.mean)) << Td(Num(r.bias)) << Td(Num(r.sd)) << Td(Num(r.rmse)) << "</tr>\n";
    if (r.quantity == "rel_h2_error") h2[{r.method, r.input}] = r.mean;
  }
  h << "</table>\n";
  if (!h2.empty()) {
    auto best = h2.begin(), worst = h2.begin();
    for (auto it = h2.begin(); it != h2.end(); ++it) {
      if (it->second < best->second) best = it;
      if (it->second > worst->second) worst = it;
    }
    h << "<p><b>Finding.</b> ";
    if (h2.size() == 1) {
      h << best->first.first << " with u = " << best->first.second << " identifies the input channel with a mean "
        << "relative H2 error of " << Num(best->second) << ".";
    } else {
      h << "Closest to the true input channel: " << best->first.first << " with u = " << best->first.second
        << " (mean relative H2 error " << Num(best->second) << "); farthest: " << worst->first.first << " with u = "
        << worst->first.second << " (" << Num(worst->second) << ", " << Num(worst->second / best->second)
        << " times as large).";
      for (const char* method : {"po-moesp", "moesp"}) {
        const auto vo = h2.find({method, "vo_position"}), truth = h2.find({method, "true_position"});
        if (vo != h2.end() && truth != h2.end()) {
          h << " " << method << ": u = VO position " << Num(vo->second) << " against u = true position "
            << Num(truth->second) << (vo->second > truth->second ? " — the VO input, which carries the error, "
                                                                    "biases the model."
                                                                  : ".");
        }
      }
    }
    h << "</p>\n";
  }
  h << "</section>\n";
  return h.str();
}

}  // namespace vodoe::results
