// `vodoe report RESULTS.h5 [--out DIR] [--alpha A] [--gnuplot EXE] [--title T] [--self-contained]
// [--format table|json]`: reads the results file of a campaign run (`vodoe run`, `vodoe merge`) and
// writes its HTML report, DIR/report.html with the figures in DIR/figures/ (results/report.h), by
// default beside the results file; --self-contained embeds the figures in the page instead. Prints the path of the page, and one line per figure gnuplot could not draw;
// with --format json {"report": path, "figures": [...], "missing_figures": [...]}.
#include <filesystem>
#include <stdexcept>

#include <boost/program_options.hpp>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "doe/scenario.h"
#include "results/campaign_store.h"
#include "results/report.h"

namespace po = boost::program_options;

namespace vodoe::cli {

namespace {

// The significance level the run used: analysis.anova.alpha of the scenario stored in the file;
// 0.05 (the scenario default) when the stored text cannot be read back.
double ScenarioAlpha(const doe::CampaignResults& results, const std::string& path) {
  if (results.scenario_text.empty()) return 0.05;
  try {
    return doe::LoadScenarioText(results.scenario_text, path + " (stored scenario)").analysis.anova.alpha;
  } catch (const std::exception&) {
    return 0.05;
  }
}

}  // namespace

int RunReportCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe report RESULTS.h5 [options]\n"
                               "Writes the HTML report (tables and gnuplot figures) of a campaign results file");
  desc.add_options()("results", po::value<std::string>(), "the results file of `vodoe run` or `vodoe merge` (.h5)")(
      "out", po::value<std::string>(), "directory of report.html and figures/ (default: that of RESULTS.h5)")(
      "alpha", po::value<double>(),
      "significance level of the marks and rejection rates (default: the scenario's analysis.anova.alpha)")(
      "gnuplot", po::value<std::string>()->default_value("gnuplot"),
      "gnuplot executable, a name on PATH or a path; \"\" draws no figures")(
      "title", po::value<std::string>()->default_value(""), "page title (default: \"vodoe campaign: SCENARIO\")")(
      "self-contained", po::bool_switch(),
      "one HTML file with the figures embedded (data: URIs, base64), for mail and wikis; no figures/ directory");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"results"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  if (!vm.count("results")) throw UsageError("give the results file to report on (vodoe report RESULTS.h5)");
  const std::string path = vm["results"].as<std::string>();
  if (vm.count("alpha")) {
    const double alpha = vm["alpha"].as<double>();
    if (!(alpha > 0.0 && alpha < 1.0)) throw UsageError("--alpha must lie in (0, 1), not " + std::to_string(alpha));
  }

  const doe::CampaignResults results = results::ReadCampaignHdf5(path);
  std::string dir;
  if (vm.count("out")) {
    dir = vm["out"].as<std::string>();
  } else {
    dir = std::filesystem::path(path).parent_path().string();
    if (dir.empty()) dir = ".";
  }
  RefuseOutputOverInputs("--out", (std::filesystem::path(dir) / "report.html").string(), {{"results file", path}});
  results::ReportOptions options;
  options.title = vm["title"].as<std::string>();
  options.gnuplot = vm["gnuplot"].as<std::string>();
  options.self_contained = vm["self-contained"].as<bool>();
  options.alpha = vm.count("alpha") ? vm["alpha"].as<double>() : ScenarioAlpha(results, path);
  const results::ReportFiles files = results::WriteReportFiles(results, dir, options);

  if (format == OutputFormat::kJson) {
    nlohmann::json j = {{"report", files.html}, {"figures", files.figures}, {"missing_figures", files.missing_figures}};
    out << j.dump(2) << "\n";
  } else {
    out << files.html << "\n";
    for (const auto& m : files.missing_figures) out << "missing figure " << m << "\n";
  }
  return 0;
}

}  // namespace vodoe::cli
