// `vodoe regress --csv F --response Y --terms A,B[,A*B] [--by YF] [--no-intercept]
// [--confidence 0.95] [--select p<0.05|top2 --model main|2way|"A,B,A*B"] [--format table|json]`:
// least-squares models of a response in natural units (thesis Table 4.1: y = a + b·x1 + c·x2 +
// d·x3), optionally separately for each level of a qualitative factor (--by), and optionally
// with the terms chosen by an ANOVA of the candidates (--select, chapter 4).
//
// A term "A*B" is the product of the numeric columns A and B. With --select the candidates of
// --terms are the ANOVA's factors (categorical, each distinct value a level) and --model its
// terms; the kept terms are then fitted as numbers.
// JSON without --by: one fit object {"n","coefficients":[{"name","estimate","se","t","p",
// "ci_low","ci_high"}],"residual_sd","df_residual","r_squared","adj_r_squared","F","p",
// "residuals":[…]} (plus "selected" with --select); with --by: {"by":"YF","groups":[{"level":…,
// "fit":{…}}]}.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/column_checks.h"
#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "estimation/linear_model/regression.h"
#include "estimation/linear_model/term_selection.h"
#include "results/csv_table.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

nlohmann::ordered_json Number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

nlohmann::ordered_json FitJson(const estimation::RegressionFit& fit) {
  nlohmann::ordered_json j;
  j["n"] = fit.residuals.size();
  j["coefficients"] = nlohmann::ordered_json::array();
  for (const auto& c : fit.coefficients) {
    j["coefficients"].push_back({{"name", c.name},
                                 {"estimate", c.estimate},
                                 {"se", Number(c.std_error)},
                                 {"t", Number(c.t)},
                                 {"p", Number(c.p)},
                                 {"ci_low", Number(c.ci_low)},
                                 {"ci_high", Number(c.ci_high)}});
  }
  j["residual_sd"] = fit.residual_sd;
  j["df_residual"] = static_cast<long>(fit.df_residual);
  j["r_squared"] = fit.r_squared;
  j["adj_r_squared"] = fit.adj_r_squared;
  j["F"] = Number(fit.f);
  j["p"] = Number(fit.p_f);
  j["residuals"] = std::vector<double>(fit.residuals.data(), fit.residuals.data() + fit.residuals.size());
  return j;
}

void PrintFit(const estimation::RegressionFit& fit, std::ostream& out) {
  std::size_t width = 11;
  for (const auto& c : fit.coefficients) width = std::max(width, c.name.size());
  char line[256];
  const int level = static_cast<int>(std::lround(100 * fit.confidence));
  std::snprintf(line, sizeof line, "%-*s %13s %12s %8s %10s %13s %13s\n", static_cast<int>(width), "Term", "Estimate",
                "Std. Error", "t", "Pr(>|t|)", ("CI " + std::to_string(level) + "% low").c_str(), "CI high");
  out << line;
  for (const auto& c : fit.coefficients) {
    std::snprintf(line, sizeof line, "%-*s %13.6g %12.4g %8.3f %10.4g %13.6g %13.6g\n", static_cast<int>(width),
                  c.name.c_str(), c.estimate, c.std_error, c.t, c.p, c.ci_low, c.ci_high);
    out << line;
  }
  std::snprintf(line, sizeof line,
                "Residual standard error %.6g on %ld d.f.; R² %.6f, adjusted R² %.6f; F %.4g, p %.4g\n",
                fit.residual_sd, static_cast<long>(fit.df_residual), fit.r_squared, fit.adj_r_squared, fit.f,
                fit.p_f);
  out << line;
}

// The regressor matrix of `terms` ("A" or "A*B") from numeric columns of `table` at `rows`.
Eigen::MatrixXd Regressors(const results::CsvTable& table, const std::vector<std::string>& terms,
                           const std::vector<std::size_t>& rows) {
  Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(terms.size()));
  for (std::size_t k = 0; k < terms.size(); ++k) {
    Eigen::VectorXd column = Eigen::VectorXd::Ones(x.rows());
    for (const auto& factor : results::SplitList(terms[k], '*')) {
      const Eigen::VectorXd v = table.Numeric(factor);
      for (std::size_t i = 0; i < rows.size(); ++i) column[static_cast<Eigen::Index>(i)] *= v[static_cast<Eigen::Index>(rows[i])];
    }
    CheckMagnitude(table, terms[k], column, rows);
    x.col(static_cast<Eigen::Index>(k)) = column;
  }
  return x;
}


}  // namespace

int RunRegressCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe regress --csv F --response Y --terms A,B[,A*B] [--by YF] [--select p<0.05|top2] [--format table|json]");
  desc.add_options()("csv", po::value<std::string>()->required(), "input CSV file, one row per run")(
      "response", po::value<std::string>()->required(), "the response column")(
      "terms", po::value<std::string>()->required(),
      "regressors in natural units, comma-separated; A*B is the product of columns A and B")(
      "by", po::value<std::string>()->default_value(""), "fit separately for each value of this column")(
      "no-intercept", po::bool_switch(), "fit without the constant term")(
      "confidence", po::value<double>()->default_value(0.95), "level of the coefficient intervals")(
      "select", po::value<std::string>()->default_value(""),
      "choose the terms by an ANOVA of the --terms factors: p<ALPHA or topK (largest F)")(
      "model", po::value<std::string>()->default_value("main"), "ANOVA model for --select: main, 2way, full or a term list");
  AddFormatOption(desc, {"table", "json"});
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, {"table", "json"});
  const std::vector<std::string> terms = results::SplitList(vm["terms"].as<std::string>());
  if (terms.empty()) throw UsageError("--terms names no column; give e.g. --terms height,tav");
  const std::string by = vm["by"].as<std::string>();
  const auto rule = ParseSelectionRule(vm["select"].as<std::string>());
  estimation::RegressionOptions options;
  options.intercept = !vm["no-intercept"].as<bool>();
  options.confidence = vm["confidence"].as<double>();
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw UsageError("--confidence " + std::to_string(options.confidence) + " is not in (0, 1)");
  }

  const std::string response = vm["response"].as<std::string>();
  results::CsvColumns columns{.numeric = {response}, .text = {}};
  for (const auto& term : terms) {
    for (const auto& factor : results::SplitList(term, '*')) columns.numeric.push_back(factor);
  }
  if (!by.empty()) columns.text.push_back(by);
  const results::CsvTable table = results::CsvTable::Read(vm["csv"].as<std::string>(), columns);

  // Groups of rows: all, or one per distinct value of --by (in order of first appearance).
  std::vector<std::pair<std::string, std::vector<std::size_t>>> groups;
  if (by.empty()) {
    std::vector<std::size_t> all(table.Rows());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    groups.emplace_back("", all);
  } else {
    const std::vector<std::string> labels = table.Text(by);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == labels[i]; });
      if (it == groups.end()) {
        groups.emplace_back(labels[i], std::vector<std::size_t>{});
        it = groups.end() - 1;
      }
      it->second.push_back(i);
    }
  }

  nlohmann::ordered_json json_groups = nlohmann::ordered_json::array();
  bool first = true;
  for (const auto& [level, rows] : groups) {
    const std::string where = by.empty() ? std::string() : " for " + by + " = " + level;
    const Eigen::VectorXd ys = CheckedResponse(table, response, rows, where);
    std::vector<std::string> used = terms;
    nlohmann::ordered_json selected;
    estimation::RegressionFit fit;
    try {
      if (rule) {
        // ANOVA of the candidate factors on this group, keep the selected terms.
        estimation::FactorialData data;
        for (const auto& f : terms) {
          if (f.find('*') != std::string::npos) {
            throw UsageError("--select takes factor names in --terms and the interactions in --model, not '" + f + "'");
          }
          const Eigen::VectorXd v = table.Numeric(f);
          Eigen::VectorXd vs(static_cast<Eigen::Index>(rows.size()));
          for (std::size_t i = 0; i < rows.size(); ++i) vs[static_cast<Eigen::Index>(i)] = v[static_cast<Eigen::Index>(rows[i])];
          CheckMagnitude(table, f, vs, rows);
          data.AddQualitativeNumeric(f, vs);
        }
        const auto fits = estimation::SelectAndFit(
            data, ys, estimation::ModelTerms::Parse(vm["model"].as<std::string>(), data.Names()), *rule, std::nullopt,
            options);
        fit = fits.front().fit;
        used = fits.front().selection.names;
        selected = used;
      } else {
        fit = estimation::FitRegression(Regressors(table, terms, rows), ys, terms, options);
      }
    } catch (const UsageError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(table.SourceName() + where + ": " + e.what());
    }
    CheckNotExactFit(table.SourceName(), where, response, fit.ss_residual, fit.ss_residual + fit.ss_regression);
    if (format == OutputFormat::kJson) {
      nlohmann::ordered_json j = FitJson(fit);
      if (rule) j["selected"] = selected;
      if (by.empty()) {
        out << j.dump(2) << "\n";
        return 0;
      }
      json_groups.push_back({{"level", level}, {"fit", j}});
      continue;
    }
    if (!first) out << "\n";
    first = false;
    out << "Least-squares model of '" << response << "'" << where << " (" << rows.size() << " runs)";
    if (rule) {
      std::string list;
      for (const auto& u : used) list += (list.empty() ? "" : ", ") + u;
      out << ", terms selected by ANOVA (" << vm["select"].as<std::string>() << "): " << (list.empty() ? "none" : list);
    }
    out << "\n";
    PrintFit(fit, out);
  }
  if (format == OutputFormat::kJson) out << nlohmann::ordered_json{{"by", by}, {"groups", json_groups}}.dump(2) << "\n";
  return 0;
}

}  // namespace vodoe::cli
