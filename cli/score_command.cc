// `vodoe score FLIGHTS.h5 MODELS.json [--table bias|flights] [--order N] [--feedthrough]
// [--format table|csv|json] [--out FILE]`: models identified offline by any tool (MODELS.json,
// results/models_file.h) scored against the truth of the flights `vodoe simulate --out F.h5
// [--all-runs]` wrote, exactly as `vodoe run` scores an identification method's models
// (doe/offline_model_scoring.h): --table bias is `vodoe export --table bias`'s rows of those
// models (doe::IdentificationBias: per cell and pooled, dropped counts), --table flights one row per
// flight and model: its comparison with the true model (CompareInnovationModels, basis-free), its
// characteristics and its Kalman predictor's E_abs on the flight (eq. 3.70).
// Only the flights MODELS.json names are scored; a flight it names that the file does not hold, a
// model of the wrong sizes, a value that is not finite or a malformed file is one error line and
// exit 1 (no output written); an entry with "error" is that flight's failed identification.
#include <algorithm>
#include <sstream>

#include <boost/program_options.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "doe/offline_model_scoring.h"
#include "results/atomic_file.h"
#include "results/flight_file_reader.h"
#include "results/models_file.h"
#include "results/table_export.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

results::ExportCell Real(double v) { return results::ExportCell(v); }
results::ExportCell Int(long long v) { return results::ExportCell(v); }

// One row per flight and variant: what the runner stores of a model under /flights/ident_variants.
results::ExportTable FlightsTable(const doe::CampaignResults& results) {
  results::ExportTable t;
  t.columns = {"flight", "campaign", "run", "cell", "method", "input", "ok", "error", "order", "truth_known",
               "rel_h2_error", "rel_h2_noise_error", "rel_h2_noise_error_generator", "rel_freq_error",
               "eig_abs", "eig_abs_true", "dsigma_B", "dsigma_B_true", "sigma_G1_max", "sigma_G2_max",
               "sigma_G3_max", "sigma_G1_max_true", "sigma_G2_max_true", "sigma_G3_max_true", "e_max",
               "noise_consistent", "E_abs_x", "E_abs_y", "E_abs_z"};
  const auto list = [](const std::vector<double>& v) {
    std::ostringstream s;
    s.precision(17);
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? " " : "") << v[i];
    return results::ExportCell(s.str());
  };
  for (const doe::FlightResult& f : results.flights) {
    for (const doe::IdentVariant& v : f.ident_variants) {
      const doe::IdentResult& id = v.ident;
      std::vector<results::ExportCell> row = {
          results::ExportCell(doe::FlightName(f)), Int(f.campaign), Int(f.run), Int(f.design_point),
          results::ExportCell(v.method), results::ExportCell(v.input), Int(id.ok ? 1 : 0),
          id.ok ? results::ExportCell(std::monostate{}) : results::ExportCell(id.error), Int(id.order),
          Int(v.truth_known ? 1 : 0), Real(v.rel_h2_error), Real(v.rel_h2_noise_error),
          Real(v.rel_h2_noise_error_generator), Real(v.rel_freq_error), list(v.eig_abs), list(v.eig_abs_true),
          Real(id.dsigma_B), Real(v.dsigma_B_true)};
      for (int a = 0; a < doe::kAxes; ++a) row.push_back(Real(id.sigma_G_max[static_cast<std::size_t>(a)]));
      for (int a = 0; a < doe::kAxes; ++a) row.push_back(Real(v.sigma_G_max_true[static_cast<std::size_t>(a)]));
      row.push_back(Real(id.e_max));
      row.push_back(Int(id.noise_consistent ? 1 : 0));
      for (int a = 0; a < doe::kAxes; ++a) row.push_back(Real(id.predictor_abs_mean[static_cast<std::size_t>(a)]));
      if (!id.ok) {  // a failed identification has no numbers, as in the runner's file
        for (std::size_t c = 8; c < row.size(); ++c) row[c] = std::monostate{};
      }
      t.rows.push_back(std::move(row));
    }
  }
  return t;
}

}  // namespace

int RunScoreCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe score FLIGHTS.h5 MODELS.json [options]\n"
      "Scores models identified offline by any tool against the truth of simulated flights, as vodoe run scores "
      "its identification methods (README, \"Score models identified by any tool\")");
  desc.add_options()("flights", po::value<std::string>(), "the flight file of vodoe simulate --out F.h5 [--all-runs]")(
      "models", po::value<std::string>(), "the models: MODELS.json (format vodoe-models, version 1)")(
      "table", po::value<std::string>()->default_value("bias"),
      "bias (vodoe export --table bias's rows of the models: per cell and pooled) or flights (one row per flight "
      "and model: comparison with the truth, characteristics, predictor)")(
      "order", po::value<int>()->default_value(0), "the order every model must have (0: any)")(
      "feedthrough", po::bool_switch(), "accept a non-zero D (analysis.ident.feedthrough); by default D must be 0")(
      "out", po::value<std::string>(), "write into this file instead of standard output");
  const std::vector<std::string> formats = {"table", "csv", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"flights", "models"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  if (!vm.count("flights") || !vm.count("models")) {
    throw UsageError("give the flight file and the models file (vodoe score FLIGHTS.h5 MODELS.json)");
  }
  const std::string table_name = vm["table"].as<std::string>();
  if (table_name != "bias" && table_name != "flights") {
    throw UsageError("--table must be bias or flights, not '" + table_name + "'");
  }
  doe::ModelScoringOptions options;
  options.order = vm["order"].as<int>();
  if (options.order < 0) throw UsageError("--order must be 0 (any) or more, not " + std::to_string(options.order));
  options.feedthrough = vm["feedthrough"].as<bool>();
  const std::string flights_path = vm["flights"].as<std::string>(), models_path = vm["models"].as<std::string>();
  if (vm.count("out")) {
    RefuseOutputOverInputs("--out", vm["out"].as<std::string>(),
                           {{"flight file", flights_path}, {"models file", models_path}});
  }

  const std::vector<doe::OfflineModel> models = results::ReadModelsFile(models_path);
  const std::vector<doe::ModelVariant> variants = doe::ModelVariantsOf(models);
  const std::map<std::string, std::vector<const doe::OfflineModel*>> by_flight = doe::ModelsByFlight(models, variants);
  const results::FlightFileReader file(flights_path);
  for (const doe::OfflineModel& m : models) {
    if (file.Has(m.flight)) continue;
    const std::vector<std::string>& names = file.Flights();
    throw std::runtime_error("The models file " + m.where + " names the flight " + m.flight + ", which the flight file '" +
                             flights_path + "' does not hold (it holds " + std::to_string(names.size()) + " flights" +
                             (names.empty() ? "" : ", " + names.front() + " … " + names.back()) + ").");
  }
  doe::CampaignResults results;
  results.scenario_name = flights_path;
  for (const std::string& name : file.Flights()) {
    const auto it = by_flight.find(name);
    if (it == by_flight.end()) continue;
    results.flights.push_back(doe::ScoreFlightModels(file.Read(name), it->second, variants, options));
  }
  // The runner's order, (campaign, run): the bias rows' quantiles do not depend on it, its sums might.
  std::sort(results.flights.begin(), results.flights.end(), [](const doe::FlightResult& a, const doe::FlightResult& b) {
    return std::pair(a.campaign, a.run) < std::pair(b.campaign, b.run);
  });

  const results::ExportTable table = table_name == "bias" ? results::ExportBiasTable(results) : FlightsTable(results);
  std::ostringstream text;
  switch (format) {
    case OutputFormat::kCsv: results::WriteTableCsv(table, text); break;
    case OutputFormat::kJson: results::WriteTableJson(table, text); break;
    case OutputFormat::kTable: {
      int failed = 0;
      for (const doe::FlightResult& f : results.flights) {
        for (const doe::IdentVariant& v : f.ident_variants) failed += !v.ident.ok;
      }
      text << "vodoe score: " << models.size() << " models of " << results.flights.size() << " flights (of "
           << file.Flights().size() << " in " << flights_path << "), " << variants.size() << " method x input, "
           << failed << " identifications failed\n\n";
      results::WriteTableText(table, text);
      for (const doe::FlightResult& f : results.flights) {
        std::istringstream notes(f.notes);
        for (std::string line; std::getline(notes, line);) text << "note: " << line << "\n";
      }
      break;
    }
  }
  if (vm.count("out")) {
    results::WriteFileAtomically(vm["out"].as<std::string>(), text.str(), "the " + table_name + " table of the scores");
  } else {
    out << text.str();
  }
  return 0;
}

}  // namespace vodoe::cli
