// `vodoe check MANIFEST [SCENARIO] [--holdout K] [--simulations S] [--band B] [--min-coverage C]
// [--seed S] [--out DIR] [--no-page] [--format table|json|csv] [--threads T]`: the posterior
// predictive check of a scenario against the logged flights of a manifest (doe/predictive_check.h):
// every logged flight simulated S times on its own pairs with the scenario's error model and
// analysed as it was; per axis and τ the share of the real Allan points inside the simulated band,
// the standardized distances per cell and τ, the same band test for the fitted terms and the
// ATE, and one verdict line. `--holdout K` fits the scenario on all but the last K trials of each
// cell (as `vodoe fit` does, DIR/fitted.yaml) and checks the K left out, so that the check is not
// made on the data the scenario was fitted to; SCENARIO is then not given.
//
// Output: the verdict line and the coverage table (table), the summary with cells and flights
// (json), or the long table of every checked point (csv); DIR/check.html with one figure per cell
// and axis (the logged curves over the simulated band) unless --no-page. Exit status 0 when the
// check passes (coverage ≥ --min-coverage on every axis), 4 when it does not.
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/threads_option.h"
#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/predictive_check.h"
#include "doe/scenario.h"
#include "doe/spectral_scenario.h"
#include "results/atomic_file.h"
#include "results/check_report.h"
#include "results/table_export.h"
#include "sim/vo_error/noise_coefficients.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

constexpr int kCheckFailed = 4;

nlohmann::ordered_json ValueJson(const doe::CheckedValue& v) {
  return {{"real", v.real}, {"low", v.low}, {"median", v.median}, {"high", v.high}, {"z", v.z}, {"inside", v.inside}};
}

}  // namespace

int RunCheckCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe check MANIFEST [SCENARIO] [options]\n"
      "Posterior predictive check: simulates every logged flight of MANIFEST with SCENARIO's error model on its own "
      "times and MOCAP track, analyses the copies as the logs were, and reports how many real Allan points lie in the "
      "simulated band (exit 4 when fewer than --min-coverage on some axis)");
  desc.add_options()("manifest", po::value<std::string>()->required(), "campaign manifest (YAML), as for vodoe analyze")(
      "scenario", po::value<std::string>(), "the scenario to check (a file, or embedded:NAME); not with --holdout")(
      "holdout", po::value<int>(), "fit on all but the last K trials of each cell (vodoe fit's spectral model) and check the K left out")(
      "simulations", po::value<int>()->default_value(200), "simulated copies of each logged flight")(
      "band", po::value<double>()->default_value(0.90), "central band of the copies a real value must lie in")(
      "min-coverage", po::value<double>()->default_value(0.85), "share of the real Allan points inside, on every axis, to pass")(
      "seed", po::value<std::uint64_t>()->default_value(1), "seed of the simulations")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<manifest name>-check)")(
      "no-page", po::bool_switch(), "do not write check.html")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads (0: all cores); no result depends on it");
  const std::vector<std::string> formats = {"table", "json", "csv"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"manifest", "scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  const bool holdout = vm.count("holdout") > 0;
  if (holdout == (vm.count("scenario") > 0)) {
    throw UsageError(holdout ? "give SCENARIO or --holdout, not both: --holdout fits the scenario it checks"
                             : "vodoe check needs a SCENARIO to check, or --holdout K to fit one on part of the trials");
  }
  doe::PredictiveCheckOptions options;
  options.simulations = vm["simulations"].as<int>();
  options.band = vm["band"].as<double>();
  options.min_coverage = vm["min-coverage"].as<double>();
  options.seed = vm["seed"].as<std::uint64_t>();
  options.threads = ThreadsOption(vm);
  if (options.simulations < 10 || options.simulations > 100000) throw UsageError("--simulations must lie in 10 … 100000");
  if (!(options.band > 0.0 && options.band < 1.0)) throw UsageError("--band must lie strictly between 0 and 1");
  if (!(options.min_coverage >= 0.0 && options.min_coverage <= 1.0)) throw UsageError("--min-coverage must lie in [0, 1]");

  const doe::Manifest manifest = doe::LoadManifestFile(vm["manifest"].as<std::string>());
  namespace fs = std::filesystem;
  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / (manifest.name + "-check");
  const doe::LoggedCampaign logged = doe::AnalyzeLoggedCampaignDetailed(manifest, options.threads);

  std::vector<std::size_t> checked;
  doe::Scenario scenario;
  std::string fitted_path;
  if (holdout) {
    const int k = vm["holdout"].as<int>();
    if (k < 1) throw UsageError("--holdout must be at least 1 trial per cell");
    std::map<std::vector<int>, std::vector<std::size_t>> cells;
    for (std::size_t i = 0; i < manifest.flights.size(); ++i) cells[manifest.flights[i].level_index].push_back(i);
    std::vector<std::size_t> training;
    for (const auto& [levels, members] : cells) {
      if (static_cast<int>(members.size()) <= k) {
        throw std::runtime_error("--holdout " + std::to_string(k) + " leaves no trial to fit on in the cell " +
                                 doe::LoggedCellLabel(manifest, manifest.flights[members.front()]) + " (" +
                                 std::to_string(members.size()) + " trials)");
      }
      training.insert(training.end(), members.begin(), members.end() - k);
      checked.insert(checked.end(), members.end() - k, members.end());
    }
    std::sort(checked.begin(), checked.end());
    std::sort(training.begin(), training.end());
    const doe::SpectralScenario fitted = doe::FitSpectralScenario(manifest, logged, training);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");
    fitted_path = (dir / "fitted.yaml").string();
    results::WriteFileAtomically(fitted_path, fitted.yaml, "the scenario fitted on the training trials");
    scenario = doe::LoadScenarioText(fitted.yaml, fitted_path);
  } else {
    scenario = doe::LoadScenario(vm["scenario"].as<std::string>());
    checked = doe::AllFlights(logged);
  }
  const doe::PredictiveCheck check = doe::RunPredictiveCheck(manifest, logged, checked, scenario, options);
  std::string page;
  if (!vm["no-page"].as<bool>()) page = results::WritePredictiveCheckPage(check, dir.string());

  if (format == OutputFormat::kCsv) {
    results::WriteTableCsv(results::PredictiveCheckTable(check), out);
  } else if (format == OutputFormat::kJson) {
    nlohmann::ordered_json cells = nlohmann::ordered_json::array();
    for (const doe::CheckedCell& c : check.cells) {
      cells.push_back({{"cell", c.cell}, {"axis", sim::kAxisNames[static_cast<std::size_t>(c.axis)]}, {"coverage", c.coverage_all},
                       {"points", c.points}, {"tau", c.tau}, {"mean_z", c.mean_z}, {"coverage_by_tau", c.coverage}});
    }
    nlohmann::ordered_json flights = nlohmann::ordered_json::array();
    for (const doe::CheckedFlight& f : check.flights) {
      nlohmann::ordered_json axes = nlohmann::ordered_json::object();
      for (int a = 0; a < 3; ++a) {
        nlohmann::ordered_json points = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < f.tau[static_cast<std::size_t>(a)].size(); ++i) {
          nlohmann::ordered_json p = ValueJson(f.allan[static_cast<std::size_t>(a)][i]);
          p["tau"] = f.tau[static_cast<std::size_t>(a)][i];
          points.push_back(p);
        }
        nlohmann::ordered_json terms = nlohmann::ordered_json::object();
        for (int k = 0; k < 5; ++k) {
          if (f.term_checked[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)]) {
            terms[sim::kNoiseCoefficientNames[static_cast<std::size_t>(k)]] = ValueJson(f.terms[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)]);
          }
        }
        axes[sim::kAxisNames[static_cast<std::size_t>(a)]] = {{"allan", points}, {"terms", terms}};
      }
      flights.push_back({{"name", f.name}, {"cell", f.cell}, {"ate_rmse", ValueJson(f.ate)}, {"axes", axes}});
    }
    out << nlohmann::ordered_json{{"manifest", manifest.name},
                                  {"scenario", check.scenario},
                                  {"fitted_scenario", fitted_path},
                                  {"simulations", options.simulations},
                                  {"band", options.band},
                                  {"min_coverage", options.min_coverage},
                                  {"passed", check.passed},
                                  {"verdict", check.verdict},
                                  {"coverage", {{"x", check.coverage[0]}, {"y", check.coverage[1]}, {"z", check.coverage[2]}}},
                                  {"points", {{"x", check.points[0]}, {"y", check.points[1]}, {"z", check.points[2]}}},
                                  {"terms_coverage", {{"x", check.terms_coverage[0]}, {"y", check.terms_coverage[1]}, {"z", check.terms_coverage[2]}}},
                                  {"ate_coverage", check.ate_coverage},
                                  {"page", page},
                                  {"cells", cells},
                                  {"flights", flights}}
               .dump(2)
        << "\n";
  } else {
    out << "vodoe check: " << check.scenario << " against " << manifest.name << ", " << check.flights.size()
        << " logged flights" << (holdout ? " held out (fitted on the others: " + fitted_path + ")" : std::string()) << ", "
        << options.simulations << " copies each\n\n";
    out << "cell                       axis   points   inside   mean z by tau (short → long)\n";
    for (const doe::CheckedCell& c : check.cells) {
      std::ostringstream z;
      for (double v : c.mean_z) z << std::showpos << std::fixed << std::setprecision(1) << v << " ";
      out << std::left << std::setw(27) << c.cell << std::setw(7) << sim::kAxisNames[static_cast<std::size_t>(c.axis)]
          << std::right << std::setw(6) << c.points << std::setw(8) << std::fixed << std::setprecision(0)
          << 100.0 * c.coverage_all << " %   " << z.str() << "\n";
    }
    out << std::fixed << std::setprecision(0) << "\nfitted terms inside: " << 100.0 * check.terms_coverage[0] << " %, "
        << 100.0 * check.terms_coverage[1] << " %, " << 100.0 * check.terms_coverage[2] << " % (x, y, z); ATE RMSE inside: "
        << 100.0 * check.ate_coverage << " %\n";
    if (!page.empty()) out << "page: " << page << "\n";
    out << check.verdict << "\n";
  }
  return check.passed ? 0 : kCheckFailed;
}

}  // namespace vodoe::cli
