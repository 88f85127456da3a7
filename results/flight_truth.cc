#include "results/flight_truth.h"

#include <fstream>
#include <stdexcept>

#include "doe/flight_analysis.h"
#include "results/atomic_file.h"
#include "results/dataset_units.h"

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

// The model seen from one input, with the minimum-phase form of its noise beside it.
nlohmann::json Model(const estimation::InnovationForm& f, const estimation::InnovationForm& reachable) {
  return {{"A", Rows(f.model.A)},
          {"B", Rows(f.model.B)},
          {"C", Rows(f.model.C)},
          {"K", Rows(f.K)},
          {"innovation_covariance", Rows(f.innovation_cov)},
          {"K_min_phase", Rows(reachable.K)},
          {"innovation_covariance_min_phase", Rows(reachable.innovation_cov)}};
}

nlohmann::json SeenFrom(const doe::StateSpaceTruth& t, doe::IdentInput input) {
  return Model(doe::TrueModelForInput(t, input), doe::ReachableModelForInput(t, input));
}

// "a,b,c" → ["a", "b", "c"].
nlohmann::json Split(const std::string& list) {
  nlohmann::json out = nlohmann::json::array();
  std::size_t start = 0;
  for (std::size_t comma; (comma = list.find(',', start)) != std::string::npos; start = comma + 1) {
    out.push_back(list.substr(start, comma - start));
  }
  out.push_back(list.substr(start));
  return out;
}

}  // namespace

nlohmann::json FlightTruthJson(const std::vector<sim::FlightRecord>& flights, const FlightFileInfo& info) {
  if (info.campaigns.size() != flights.size()) {
    throw std::invalid_argument("The flight truth needs the campaign of every flight: " + std::to_string(flights.size()) +
                                " flights, " + std::to_string(info.campaigns.size()) + " campaigns.");
  }
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const sim::FlightRecord& r = flights[i];
    const sim::VoErrorParameters& e = r.spec.error;
    nlohmann::json values = nlohmann::json::array();
    for (int a = 0; a < 3; ++a) values.push_back({e.noise[a].N, e.noise[a].K, e.noise[a].T_B, e.noise[a].Q_B, e.noise[a].R});
    nlohmann::json components = nlohmann::json::array();
    if (e.use_noise) components.push_back("noise");
    if (e.use_state_space) components.push_back("state_space");
    if (e.use_physical) components.push_back("physical");
    if (e.use_spectral) components.push_back("spectral");
    const doe::StateSpaceTruth t = doe::StateSpaceTruthOf(e);
    nlohmann::json ss = {{"used", t.present}, {"alone", t.alone}, {"generator_input", t.generator_input}};
    if (t.present) {
      ss["tav"] = t.tav;
      ss["A"] = Rows(t.A);
      ss["B"] = Rows(t.B);
      ss["C"] = Rows(t.C);
      ss["K"] = Rows(t.K);
      ss["innovation_covariance"] = Rows(t.innovation_cov);
      ss["K_min_phase"] = Rows(t.K_min_phase);
      ss["innovation_covariance_min_phase"] = Rows(t.innovation_cov_min_phase);
      ss["seen_from"] = {{"vo_position", SeenFrom(t, doe::IdentInput::kVoPosition)},
                         {"true_position", SeenFrom(t, doe::IdentInput::kTruePosition)}};
    }
    list.push_back({{"campaign", info.campaigns[i]},
                    {"run", info.run},
                    {"design_point", r.spec.key.design_point},
                    {"replicate", info.replicate},
                    {"stream_replicate", r.spec.key.replicate},
                    {"cell", r.spec.cell},
                    {"tav", r.spec.tav},
                    {"rate", e.rate},
                    {"components", components},
                    {"noise_coefficients",
                     {{"axes", {"x", "y", "z"}},
                      {"terms", {"N", "K", "T_B", "Q_B", "R"}},
                      {"units", Split(kNoiseTermUnits)},
                      {"values", values}}},
                    {"state_space", ss}});
  }
  return {{"format", "vodoe-flight-truth"},
          {"version", 2},
          {"scenario", info.scenario_name},
          {"seed", flights.empty() ? 0 : flights.front().spec.key.seed},
          {"run", info.run},
          {"design_point", flights.empty() ? 0 : flights.front().spec.key.design_point},
          {"replicate", info.replicate},
          {"units",
           {{"rate", "Hz"},
            {"tav", "rad/s"},
            {"A", "1"},
            {"B", "1"},
            {"C", "1"},
            {"K", "1"},
            {"innovation_covariance", "m^2"},
            {"frame", kWorldFrame}}},
          {"flights", list}};
}

std::string TruthSidecarPath(const std::string& csv_path) {
  const std::string ext = ".csv";
  if (csv_path.size() >= ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0) {
    return csv_path.substr(0, csv_path.size() - ext.size()) + ".truth.json";
  }
  return csv_path + ".truth.json";
}

void WriteFlightTruthSidecar(const std::string& csv_path, const std::vector<sim::FlightRecord>& flights,
                             const FlightFileInfo& info) {
  const std::string path = TruthSidecarPath(csv_path);
  WriteFileAtomically(path, FlightTruthJson(flights, info).dump(1) + "\n", "the flight truth");
}

}  // namespace vodoe::results
