// `vodoe export RESULTS.h5 --table runs|anova|bias|models|cv|interpolation [--format csv|json] [--out FILE]
// [--select p<0.05|topK] [--split FACTOR|none] [--predictor-campaigns N] [--threshold T] [--threads T]`: one table of a campaign results file as rows for
// pandas, R or MATLAB (results/table_export.h says what each table holds); CSV with a header line
// or JSON as an array of objects, on standard output or into FILE. --select, --split and --folds
// set the chapter-4 model building of the models and cv tables.
#include <sstream>

#include <boost/program_options.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "results/atomic_file.h"
#include "results/table_export.h"

namespace po = boost::program_options;

namespace vodoe::cli {

int RunExportCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe export RESULTS.h5 --table runs|anova|bias|models|cv|interpolation [options]\n"
                               "Writes one table of a campaign results file as CSV (header line) or JSON (array of objects)");
  desc.add_options()("results", po::value<std::string>(), "the results file of `vodoe run`, `merge` or `analyze` (.h5)")(
      "table", po::value<std::string>(),
      "runs (one row per flight: levels, status, every per-flight number), anova (every source, Error and Total "
      "row of every campaign), bias (fits against the truth per cell and pooled), models, cv, interpolation (the "
      "identified matrices interpolated in TAV per campaign: stability of A - KC per level)")(
      "out", po::value<std::string>(), "write into this file instead of standard output")(
      "select", po::value<std::string>()->default_value("p<0.05"),
      "models: the term-selection rule of the re-run chapter 4, p<ALPHA (ANOVA p-value) or topK (K largest F)")(
      "split", po::value<std::string>(),
      "models: the two-level factor to fit by level (default: the scenario's yaw-following factor; none: no split)")(
      "folds", po::value<int>()->default_value(4), "cv: k of the k-fold cross-validation (>= 2)")(
      "predictor-campaigns", po::value<int>()->default_value(4),
      "cv: campaigns flown again as held-out flights of the predictor cross-validation (0: all)")(
      "threshold", po::value<double>()->default_value(doe::MatrixInterpolationStudyOptions{}.mean_difference_threshold),
      "interpolation, cv: an entry is linear in TAV when its level means differ by more than this (eq. 4.71-4.74)")(
      "threads", po::value<int>()->default_value(0), "cv: threads flying the held-out flights (0: all cores)");
  const std::vector<std::string> formats = {"csv", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"results"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  if (!vm.count("results")) throw UsageError("give the results file to export from (vodoe export RESULTS.h5 --table T)");
  if (!vm.count("table")) throw UsageError("give the table to export with --table (runs, anova, bias, models, cv or interpolation)");
  const std::string table_name = vm["table"].as<std::string>();
  bool known = false;
  for (const std::string& n : results::ExportTableNames()) known = known || n == table_name;
  if (!known) throw UsageError("--table must be one of runs, anova, bias, models, cv, interpolation, not '" + table_name + "'");

  doe::ModelBuildingOptions model_building;
  const auto rule = ParseSelectionRule(vm["select"].as<std::string>());
  if (!rule) throw UsageError("--select must be p<ALPHA or topK, not '" + vm["select"].as<std::string>() + "'");
  model_building.rule = *rule;
  model_building.folds = vm["folds"].as<int>();
  if (model_building.folds < 2) throw UsageError("--folds must be at least 2, not " + std::to_string(model_building.folds));
  if (vm.count("split")) model_building.split_by = vm["split"].as<std::string>() == "none" ? "" : vm["split"].as<std::string>();
  doe::PredictorCrossValidationOptions predictor;
  predictor.max_campaigns = vm["predictor-campaigns"].as<int>();
  if (predictor.max_campaigns < 0) {
    throw UsageError("--predictor-campaigns must be 0 (all) or more, not " + std::to_string(predictor.max_campaigns));
  }
  predictor.threads = vm["threads"].as<int>();
  if (predictor.threads < 0) throw UsageError("--threads must be 0 (all cores) or more, not " + std::to_string(predictor.threads));
  predictor.interpolation.mean_difference_threshold = vm["threshold"].as<double>();
  if (!(predictor.interpolation.mean_difference_threshold >= 0.0)) {
    throw UsageError("--threshold must be >= 0, not " + std::to_string(predictor.interpolation.mean_difference_threshold));
  }
  if (vm.count("out")) RefuseOutputOverInputs("--out", vm["out"].as<std::string>(), {{"results file", vm["results"].as<std::string>()}});
  const results::ExportTable table =
      results::ExportNamedTable(vm["results"].as<std::string>(), table_name, model_building, predictor);
  std::ostringstream text;
  if (format == OutputFormat::kJson) {
    results::WriteTableJson(table, text);
  } else {
    results::WriteTableCsv(table, text);
  }
  if (vm.count("out")) {
    // Beside the target and renamed: an earlier export survives a full disk.
    results::WriteFileAtomically(vm["out"].as<std::string>(), text.str(), "the " + table_name + " table");
  } else {
    out << text.str();
  }
  return 0;
}

}  // namespace vodoe::cli
