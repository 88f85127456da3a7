// `vodoe compare RESULTS.h5 RESULTS.h5 … [--label NAME]… [--metric M]… [--figures DIR]
// [--format table|csv|json]`: with --figures, DIR/compare_<metric>.png, a box plot per metric
// across the estimators (results/comparison_figures.h), beside the table.
// VO estimators compared on the same sequences (doe/estimator_comparison.h) — each file one
// estimator's `vodoe analyze` results, its label the manifest's name unless --label gives one (as
// many --label as files, in order). Per metric (default ate_rmse and rot_ape_rmse; any per-flight
// quantity of doe/pooled_flights.h) a table of sequences × estimators, the best of each sequence
// marked *, and the mean over the sequences each estimator has.
// CSV: one row per metric × sequence × estimator: metric,unit,sequence,estimator,value,best (1/0).
// JSON: {"estimators":[{"label","file"}],"sequences":[…],"metrics":[{"metric","unit",
// "rows":[{"sequence","values":{label: v|null},"best":label|null}],"mean":{label: v|null},
// "sequences_with":{label: n}}]}.
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "doe/estimator_comparison.h"
#include "results/campaign_store.h"
#include "results/comparison_figures.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

std::string Figure(double v) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::setprecision(5) << v;
  return s.str();
}

nlohmann::ordered_json Finite(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

}  // namespace

int RunCompareCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe compare RESULTS.h5 RESULTS.h5 ... [options]\n"
      "Compares VO estimators on the same sequences: each results file one estimator's vodoe analyze");
  desc.add_options()("results", po::value<std::vector<std::string>>()->required(), "results files of vodoe analyze")(
      "label", po::value<std::vector<std::string>>(), "the estimator's name, one per results file in order (default: the manifest name)")(
      "metric", po::value<std::vector<std::string>>(),
      "per-flight figure to compare (repeatable; default ate_rmse and rot_ape_rmse), e.g. sim3_scale, "
      "rpe_trans_mean[L=1], evo_rpe_rmse[trans_part, 1 f], N_x")(
      "figures", po::value<std::string>(), "also draw one box plot per metric across the estimators into this directory");
  const std::vector<std::string> formats = {"table", "csv", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"results*"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  const std::vector<std::string> files = vm["results"].as<std::vector<std::string>>();
  std::vector<std::string> labels;
  if (vm.count("label")) {
    labels = vm["label"].as<std::vector<std::string>>();
    if (labels.size() != files.size()) {
      throw UsageError("--label is given " + std::to_string(labels.size()) + " times for " + std::to_string(files.size()) +
                       " results files; give one label per file, in the files' order, or none.");
    }
  }
  const std::vector<std::string> metrics =
      vm.count("metric") ? vm["metric"].as<std::vector<std::string>>() : std::vector<std::string>{"ate_rmse", "rot_ape_rmse"};
  std::vector<std::pair<std::string, doe::CampaignResults>> estimators;
  for (std::size_t i = 0; i < files.size(); ++i) {
    doe::CampaignResults r = results::ReadCampaignHdf5(files[i]);
    const std::string label = labels.empty() ? (r.scenario_name.empty() ? files[i] : r.scenario_name) : labels[i];
    estimators.emplace_back(label, std::move(r));
  }
  const doe::EstimatorComparison c = doe::CompareEstimators(estimators, metrics);
  const std::size_t n_e = c.estimators.size();
  if (vm.count("figures")) results::DrawComparisonBoxplots(c, vm["figures"].as<std::string>());

  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json j;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (std::size_t e = 0; e < n_e; ++e) list.push_back({{"label", c.estimators[e]}, {"file", files[e]}});
    j["estimators"] = list;
    j["sequences"] = c.sequences;
    nlohmann::ordered_json ms = nlohmann::ordered_json::array();
    for (const doe::ComparedMetric& m : c.metrics) {
      nlohmann::ordered_json rows = nlohmann::ordered_json::array();
      for (std::size_t s = 0; s < c.sequences.size(); ++s) {
        nlohmann::ordered_json values = nlohmann::ordered_json::object();
        for (std::size_t e = 0; e < n_e; ++e) values[c.estimators[e]] = Finite(m.values[s][e]);
        rows.push_back({{"sequence", c.sequences[s]},
                        {"values", values},
                        {"best", m.best[s] < 0 ? nlohmann::ordered_json(nullptr)
                                               : nlohmann::ordered_json(c.estimators[static_cast<std::size_t>(m.best[s])])}});
      }
      nlohmann::ordered_json mean = nlohmann::ordered_json::object(), with = nlohmann::ordered_json::object();
      for (std::size_t e = 0; e < n_e; ++e) {
        mean[c.estimators[e]] = Finite(m.mean[e]);
        with[c.estimators[e]] = m.sequences_with[e];
      }
      ms.push_back({{"metric", m.name}, {"unit", m.unit}, {"rows", rows}, {"mean", mean}, {"sequences_with", with}});
    }
    j["metrics"] = ms;
    out << j.dump(2) << "\n";
    return 0;
  }
  if (format == OutputFormat::kCsv) {
    const auto quoted = [](const std::string& s) {
      if (s.find_first_of(",\"\n") == std::string::npos) return s;
      std::string q = "\"";
      for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      return q + "\"";
    };
    out << "metric,unit,sequence,estimator,value,best\n";
    for (const doe::ComparedMetric& m : c.metrics) {
      for (std::size_t s = 0; s < c.sequences.size(); ++s) {
        for (std::size_t e = 0; e < n_e; ++e) {
          out << quoted(m.name) << ',' << quoted(m.unit) << ',' << quoted(c.sequences[s]) << ',' << quoted(c.estimators[e])
              << ',';
          if (std::isfinite(m.values[s][e])) out << std::setprecision(17) << m.values[s][e];
          out << ',' << (m.best[s] == static_cast<int>(e) ? 1 : 0) << '\n';
        }
      }
    }
    return 0;
  }
  std::size_t name_width = 8;
  for (const std::string& s : c.sequences) name_width = std::max(name_width, s.size());
  std::vector<std::size_t> widths;
  for (const std::string& e : c.estimators) widths.push_back(std::max<std::size_t>(12, e.size() + 1));
  out << "vodoe compare: " << n_e << " estimator" << (n_e == 1 ? "" : "s") << " on " << c.sequences.size() << " sequence"
      << (c.sequences.size() == 1 ? "" : "s") << " (* = best of the sequence)\n";
  for (const doe::ComparedMetric& m : c.metrics) {
    out << "\n" << m.name << (m.unit.empty() ? "" : " [" + m.unit + "]") << "\n";
    out << std::left << std::setw(static_cast<int>(name_width)) << "sequence" << std::right;
    for (std::size_t e = 0; e < n_e; ++e) out << "  " << std::setw(static_cast<int>(widths[e])) << c.estimators[e];
    out << "\n";
    for (std::size_t s = 0; s < c.sequences.size(); ++s) {
      out << std::left << std::setw(static_cast<int>(name_width)) << c.sequences[s] << std::right;
      for (std::size_t e = 0; e < n_e; ++e) {
        out << "  " << std::setw(static_cast<int>(widths[e]))
            << (Figure(m.values[s][e]) + (m.best[s] == static_cast<int>(e) ? "*" : " "));
      }
      out << "\n";
    }
    out << std::left << std::setw(static_cast<int>(name_width)) << "mean" << std::right;
    for (std::size_t e = 0; e < n_e; ++e) {
      out << "  " << std::setw(static_cast<int>(widths[e]))
          << (Figure(m.mean[e]) + " (" + std::to_string(m.sequences_with[e]) + ")");
    }
    out << "\n";
  }
  return 0;
}

}  // namespace vodoe::cli
