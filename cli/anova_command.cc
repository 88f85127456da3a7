// `vodoe anova --csv F --response Y --factors A,B,... [--model main|2way|full|"A,B,A*B"]
// [--sstype 1|2|3] [--covariates X,...] [--format table|json]`: the n-way ANOVA table of one
// response of a factorial CSV (thesis sections 2.2, 2.3, 3.3).
//
// Factor columns may hold numbers or text; both are categorical factors (each distinct value a
// level) unless named in --covariates, which makes a numeric column a quantitative covariate.
// JSON: {"sources":[{"name","ss","df","ms","F","p"}...],"error":{"ss","df","ms"},
//        "total":{"ss","df"},"residuals":[...]} with interactions named "A*B" in model order.
// --diagnostics adds the residuals' Shapiro-Wilk test, the normal-probability-plot points (Blom
// positions) and the level means with the mean variation of every categorical factor (JSON keys
// "normality", "normal_plot", "means" after "residuals").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/column_checks.h"
#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/diagnostics.h"
#include "estimation/linear_model/factor_means.h"
#include "results/csv_table.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

std::string Format(double v, const char* fmt = "%.6g") {
  if (std::isnan(v)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}

nlohmann::ordered_json Number(double v) {
  if (!std::isfinite(v)) return nullptr;  // JSON has no NaN/Inf (F when the error SS is 0)
  return v;
}

}  // namespace

int RunAnovaCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe anova --csv F --response Y --factors A,B,... [--model main|2way|full|\"A,B,A*B\"] "
      "[--sstype 1|2|3] [--covariates X] [--format table|json]");
  desc.add_options()("csv", po::value<std::string>()->required(), "input CSV file, one row per run")(
      "response", po::value<std::string>()->required(), "the response column")(
      "factors", po::value<std::string>()->required(), "factor columns, comma-separated, in model order")(
      "model", po::value<std::string>()->default_value("main"),
      "main (main effects, the thesis' 1-way), 2way (main effects + two-factor interactions), full, "
      "or an explicit term list such as \"A,B,A*B\"")(
      "sstype", po::value<int>()->default_value(3), "sums of squares: 1 (sequential), 2, 3 (marginal, as anovan)")(
      "covariates", po::value<std::string>()->default_value(""),
      "factors (of --factors) to treat as numeric covariates instead of categories")(
      "diagnostics", po::bool_switch(),
      "also report the residuals' normality test and normal-plot points, and the level means");
  AddFormatOption(desc, {"table", "json"});
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, {"table", "json"});
  const int sstype = vm["sstype"].as<int>();
  if (sstype < 1 || sstype > 3) {
    throw UsageError("--sstype " + std::to_string(sstype) + " is not one of 1, 2, 3");
  }
  const std::vector<std::string> factors = results::SplitList(vm["factors"].as<std::string>());
  if (factors.empty()) throw UsageError("--factors names no column; give e.g. --factors height,tav");
  const std::vector<std::string> covariates = results::SplitList(vm["covariates"].as<std::string>());
  for (const auto& c : covariates) {
    if (std::find(factors.begin(), factors.end(), c) == factors.end()) {
      throw UsageError("--covariates names '" + c + "', which is not one of --factors");
    }
  }

  const std::string response = vm["response"].as<std::string>();
  results::CsvColumns columns{.numeric = {response}, .text = {}};
  for (const auto& f : factors) {
    const bool covariate = std::find(covariates.begin(), covariates.end(), f) != covariates.end();
    (covariate ? columns.numeric : columns.text).push_back(f);
  }
  const results::CsvTable table = results::CsvTable::Read(vm["csv"].as<std::string>(), columns);
  const Eigen::VectorXd y = CheckedResponse(table, response);
  estimation::FactorialData data;
  for (const auto& f : factors) {
    if (std::find(covariates.begin(), covariates.end(), f) != covariates.end()) {
      const Eigen::VectorXd x = table.Numeric(f);
      CheckMagnitude(table, f, x);
      data.AddCovariate(f, x);
    } else {
      data.AddQualitative(f, CheckedLevels(table, f));
    }
  }
  const estimation::ModelTerms terms = estimation::ModelTerms::Parse(vm["model"].as<std::string>(), data.Names());
  const estimation::AnovaModel model(data, terms, {.type = static_cast<estimation::SumOfSquares>(sstype)});
  const estimation::AnovaTable t = model.Analyze(y);
  if (t.error.df > 0) CheckNotExactFit(table.SourceName(), "", response, t.error.ss, t.total.ss);
  const bool diagnostics = vm["diagnostics"].as<bool>();
  estimation::NormalityTest normality;
  std::vector<estimation::NormalPlotPoint> plot;
  std::vector<estimation::LevelMeans> means;
  if (diagnostics) {
    normality = estimation::ShapiroWilk(t.residuals);
    plot = estimation::NormalProbabilityPlot(t.residuals, estimation::PlottingPosition::kBlom);
    means = estimation::MainEffectMeans(data, y);
  }

  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json j;
    j["sources"] = nlohmann::ordered_json::array();
    for (const auto& s : t.sources) {
      j["sources"].push_back({{"name", s.name},
                              {"ss", s.ss},
                              {"df", static_cast<long>(s.df)},
                              {"ms", s.ms},
                              {"F", Number(s.f)},
                              {"p", Number(s.p)}});
    }
    j["error"] = {{"ss", t.error.ss}, {"df", static_cast<long>(t.error.df)}, {"ms", t.error.ms}};
    j["total"] = {{"ss", t.total.ss}, {"df", static_cast<long>(t.total.df)}};
    j["residuals"] = std::vector<double>(t.residuals.data(), t.residuals.data() + t.residuals.size());
    if (diagnostics) {
      j["normality"] = {{"method", normality.method}, {"W", normality.statistic}, {"p", normality.p}};
      nlohmann::ordered_json points = nlohmann::ordered_json::array();
      for (const auto& pt : plot) {
        points.push_back({{"row", pt.row + 1}, {"residual", pt.value}, {"probability", pt.probability},
                          {"normal_quantile", pt.normal_quantile}});
      }
      j["normal_plot"] = {{"positions", estimation::PlottingPositionName(estimation::PlottingPosition::kBlom)},
                          {"points", points}};
      nlohmann::ordered_json m = nlohmann::ordered_json::array();
      for (const auto& lm : means) {
        m.push_back({{"factor", lm.factor},
                     {"levels", lm.levels},
                     {"means", std::vector<double>(lm.means.data(), lm.means.data() + lm.means.size())},
                     {"variation", lm.variation}});
      }
      j["means"] = m;
    }
    out << j.dump(2) << "\n";
    return 0;
  }
  static const char* const kTypeNames[] = {"", "I", "II", "III"};
  out << "Analysis of variance of '" << response << "' (" << table.Rows() << " runs, Type " << kTypeNames[sstype]
      << " sums of squares)\n\n";
  std::size_t width = 6;
  for (const auto& s : t.sources) width = std::max(width, s.name.size());
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %12s %5s %12s %9s %9s\n", static_cast<int>(width), "Source", "Sum Sq.",
                "d.f.", "Mean Sq.", "F", "Prob>F");
  out << line;
  for (const auto& s : t.sources) {
    std::snprintf(line, sizeof line, "%-*s %12s %5ld %12s %9s %9s\n", static_cast<int>(width), s.name.c_str(),
                  Format(s.ss).c_str(), static_cast<long>(s.df), Format(s.ms).c_str(), Format(s.f, "%.2f").c_str(),
                  Format(s.p, "%.4g").c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, "%-*s %12s %5ld %12s\n", static_cast<int>(width), "Error", Format(t.error.ss).c_str(),
                static_cast<long>(t.error.df), Format(t.error.ms).c_str());
  out << line;
  std::snprintf(line, sizeof line, "%-*s %12s %5ld\n", static_cast<int>(width), "Total", Format(t.total.ss).c_str(),
                static_cast<long>(t.total.df));
  out << line;
  if (diagnostics) {
    out << "\nResiduals: " << normality.method << " W = " << Format(normality.statistic, "%.5f")
        << ", p = " << Format(normality.p, "%.4g") << "\n\nLevel means (mean variation = last level - first level)\n";
    for (const auto& lm : means) {
      out << "  " << lm.factor << ":";
      for (std::size_t l = 0; l < lm.levels.size(); ++l) out << " " << lm.levels[l] << " " << Format(lm.means[static_cast<Eigen::Index>(l)]) << ";";
      out << " variation " << Format(lm.variation) << "\n";
    }
  }
  return 0;
}

}  // namespace vodoe::cli
