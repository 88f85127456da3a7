#include "results/flight_truth.h"

#include <fstream>
#include <stdexcept>

#include "doe/flight_analysis.h"

namespace vodoe::results {
namespace {

nlohmann::json Rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json Model(const estimation::InnovationForm& f) {
  return {{"A", Rows(f.model.A)}, {"B", Rows(f.model.B)}, {"C", Rows(f.model.C)}, {"K", Rows(f.K)}};
}

}  // namespace

nlohmann::json FlightTruthJson(const std::vector<sim::FlightRecord>& flights) {
  nlohmann::json list = nlohmann::json::array();
  for (const sim::FlightRecord& r : flights) {
    const sim::VoErrorParameters& e = r.spec.error;
    nlohmann::json values = nlohmann::json::array();
    for (int a = 0; a < 3; ++a) values.push_back({e.noise[a].N, e.noise[a].K, e.noise[a].T_B, e.noise[a].Q_B, e.noise[a].R});
    nlohmann::json components = nlohmann::json::array();
    if (e.use_noise) components.push_back("noise");
    if (e.use_state_space) components.push_back("state_space");
    if (e.use_physical) components.push_back("physical");
    const doe::StateSpaceTruth t = doe::StateSpaceTruthOf(e);
    nlohmann::json ss = {{"used", t.present}, {"alone", t.alone}, {"generator_input", t.generator_input}};
    if (t.present) {
      ss["tav"] = t.tav;
      ss["A"] = Rows(t.A);
      ss["B"] = Rows(t.B);
      ss["C"] = Rows(t.C);
      ss["K"] = Rows(t.K);
      ss["innovation_covariance"] = Rows(t.innovation_cov);
      ss["seen_from"] = {{"vo_position", Model(doe::TrueModelForInput(t, doe::IdentInput::kVoPosition))},
                         {"true_position", Model(doe::TrueModelForInput(t, doe::IdentInput::kTruePosition))}};
    }
    list.push_back({{"replicate", r.spec.key.replicate + 1},
                    {"design_point", r.spec.key.design_point},
                    {"rate", e.rate},
                    {"components", components},
                    {"noise_coefficients", {{"axes", {"x", "y", "z"}}, {"terms", {"N", "K", "T_B", "Q_B", "R"}}, {"values", values}}},
                    {"state_space", ss}});
  }
  return {{"format", "vodoe-flight-truth"}, {"version", 1}, {"replicates", list}};
}

std::string TruthSidecarPath(const std::string& csv_path) {
  const std::string ext = ".csv";
  if (csv_path.size() >= ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0) {
    return csv_path.substr(0, csv_path.size() - ext.size()) + ".truth.json";
  }
  return csv_path + ".truth.json";
}

void WriteFlightTruthSidecar(const std::string& csv_path, const std::vector<sim::FlightRecord>& flights) {
  const std::string path = TruthSidecarPath(csv_path);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("Cannot open '" + path + "' for the flight truth; check that its directory exists.");
  out << FlightTruthJson(flights).dump(1) << "\n";
  if (!out.flush()) throw std::runtime_error("Writing the flight truth '" + path + "' failed (is the disk full?).");
}

}  // namespace vodoe::results
