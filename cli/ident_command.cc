// `vodoe ident --csv F --inputs u1,u2,u3 --outputs y1,y2,y3 [--order N|auto] [--block-rows S]
// [--method moesp|po-moesp|indirect-po-moesp --reference r1,r2,r3] [--noise-model prediction-error|riccati]
// [--no-feedthrough] [--shift ls|tls] [--format table|json]`:
// subspace identification (thesis section 3.1) of an innovation-form model
// x(t+1) = A x + B u + K e, y = C x + D u + e from the named CSV columns, with the singular
// values that decide the order, the eigenvalues of A, the model characteristics of section
// 3.3 (Delta sigma_B, sigma_G max over [0, Nyquist], e max over the output samples), and the
// noise model's checks: Σe against the covariance of the returned predictor's own one-step
// residuals per output, the residuals' Ljung–Box whiteness and their correlation with past inputs.
// indirect-po-moesp identifies the closed loop u = r + y through the reference columns r
// (--reference, as many as outputs) and reports the model from u. A noise model that cannot be
// estimated leaves the deterministic part printed and one line saying K is unavailable.
//
// JSON: {"method","order","order_automatic","block_rows","samples","A":[[…]],"B","C","D","K",
// "innovation_cov","x0":[…],"predictor_x0":[…],"singular_values":[…],"eig_A":[[re,im],…],"rq_route",
// "predictor_spectral_radius","noise_model":{"route","available","note","consistent",
// "innovation_cov_ratio":[…],"ljung_box_p":[…],"input_correlation_p":[…],"lags"},
// "characteristics":{"dsigma_B","sigma_G_max":[…],"omega_at_max":[…],"e_max"}} (K, Σe and the
// predictor's figures null when the noise model is unavailable).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "estimation/subspace/model_characteristics.h"
#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/subspace_identification.h"
#include "results/csv_table.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json VectorJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

void PrintMatrix(std::ostream& out, const char* name, const Eigen::MatrixXd& m) {
  out << name << " =\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out << " ";
    for (Eigen::Index c = 0; c < m.cols(); ++c) out << " " << std::setw(14) << m(r, c);
    out << "\n";
  }
}

// A column of the table that holds a NaN or ±Inf: name it with its file line.
Eigen::MatrixXd ReadColumns(const results::CsvTable& table, const std::vector<std::string>& names, const char* what) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(table.Rows()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const Eigen::VectorXd col = table.Numeric(names[c], /*allow_non_finite=*/true);
    for (Eigen::Index t = 0; t < col.size(); ++t) {
      if (!std::isfinite(col[t])) {
        std::ostringstream msg;
        msg << table.SourceName() << ":" << table.LineOfRow(static_cast<std::size_t>(t)) << ": " << what
            << " column '" << names[c] << "' is " << col[t] << "; every sample must be a finite number";
        throw std::invalid_argument(msg.str());
      }
    }
    m.col(static_cast<Eigen::Index>(c)) = col;
  }
  return m;
}

}  // namespace

int RunIdentCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe ident --csv F --inputs U1,U2,... --outputs Y1,Y2,... [options]");
  desc.add_options()
      ("csv", po::value<std::string>()->required(), "input CSV file (header line, one column per signal)")
      ("inputs", po::value<std::string>()->required(), "comma-separated input columns u (thesis: VO position)")
      ("outputs", po::value<std::string>()->required(), "comma-separated output columns y (thesis: VO error)")
      ("order", po::value<std::string>()->default_value("auto"), "model order n (1 <= n < block rows) or auto")
      ("block-rows", po::value<int>()->default_value(10), "block rows s of the Hankel matrices")
      ("method", po::value<std::string>()->default_value("po-moesp"), "moesp, po-moesp or indirect-po-moesp")
      ("reference", po::value<std::string>(),
       "indirect-po-moesp: comma-separated reference columns r of the loop u = r + y (e.g. the true position)")
      ("noise-model", po::value<std::string>()->default_value("prediction-error"),
       "K and innovation covariance: prediction-error (refined, Σe = residual covariance) or riccati (the "
       "state-residual Riccati step alone)")
      ("no-feedthrough", "force D = 0 (the thesis' choice)")
      ("shift", po::value<std::string>()->default_value("ls"), "A by shift invariance: ls or tls")
      ("grid", po::value<int>()->default_value(1024), "frequency grid points on [0, Nyquist] for sigma_G max");
  AddFormatOption(desc, {"table", "json"});
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, {"table", "json"});

  estimation::SubspaceOptions options;
  try {
    options.method = estimation::ParseSubspaceMethod(vm["method"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--method: ") + e.what());
  }
  const std::string noise_model = vm["noise-model"].as<std::string>();
  if (noise_model == "prediction-error") {
    options.noise_route = estimation::NoiseModelRoute::kPredictionError;
  } else if (noise_model == "riccati") {
    options.noise_route = estimation::NoiseModelRoute::kRiccati;
  } else {
    throw UsageError("--noise-model '" + noise_model + "' is not one of: prediction-error, riccati");
  }
  const bool indirect = options.method == estimation::SubspaceMethod::kIndirectPoMoesp;
  if (indirect != (vm.count("reference") > 0)) {
    throw UsageError(indirect ? "--method indirect-po-moesp needs --reference (the columns r of the loop u = r + y)"
                              : "--reference is for --method indirect-po-moesp only");
  }
  options.block_rows = vm["block-rows"].as<int>();
  if (options.block_rows < 2) {
    throw UsageError("--block-rows " + std::to_string(options.block_rows) + " is too small; give at least 2");
  }
  const std::string order = vm["order"].as<std::string>();
  if (order != "auto") {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(order, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != order.size() || n < 1) throw UsageError("--order '" + order + "' is not a positive integer or auto");
    if (n >= options.block_rows) {
      throw UsageError("--order " + order + " is not below --block-rows " + std::to_string(options.block_rows) +
                       "; the order must be smaller than the block rows (raise --block-rows)");
    }
    options.order = n;
  }
  options.feedthrough = vm.count("no-feedthrough") == 0;
  const std::string shift = vm["shift"].as<std::string>();
  if (shift == "ls") {
    options.shift_solver = estimation::ShiftSolver::kLeastSquares;
  } else if (shift == "tls") {
    options.shift_solver = estimation::ShiftSolver::kTotalLeastSquares;
  } else {
    throw UsageError("--shift '" + shift + "' is not one of: ls, tls");
  }
  const int grid = vm["grid"].as<int>();
  // σ_G max is the largest singular value over the grid: past 10^6 points the maximum no longer
  // moves (the response is smooth between them), while the evaluation at 10^9 points ran out of
  // memory (issue 25) and at 10^8 took minutes.
  constexpr int kMaxGrid = 1000000;
  if (grid < 2 || grid > kMaxGrid) {
    throw UsageError("--grid must be from 2 to " + std::to_string(kMaxGrid) + " frequency points, not " + std::to_string(grid));
  }

  const std::vector<std::string> input_names = results::SplitList(vm["inputs"].as<std::string>());
  const std::vector<std::string> output_names = results::SplitList(vm["outputs"].as<std::string>());
  if (input_names.empty() || output_names.empty()) throw UsageError("--inputs and --outputs need at least one column each");
  const std::vector<std::string> reference_names =
      indirect ? results::SplitList(vm["reference"].as<std::string>()) : std::vector<std::string>{};
  if (indirect && (reference_names.size() != output_names.size() || input_names.size() != output_names.size())) {
    throw UsageError("--method indirect-po-moesp: the loop u = r + y needs as many --inputs and --reference columns "
                     "as --outputs (" + std::to_string(output_names.size()) + ")");
  }
  results::CsvColumns columns{.numeric = input_names, .text = {}};
  columns.numeric.insert(columns.numeric.end(), output_names.begin(), output_names.end());
  columns.numeric.insert(columns.numeric.end(), reference_names.begin(), reference_names.end());
  const results::CsvTable table = results::CsvTable::Read(vm["csv"].as<std::string>(), columns);
  const Eigen::MatrixXd u = ReadColumns(table, input_names, "input");
  const Eigen::MatrixXd y = ReadColumns(table, output_names, "output");

  estimation::SubspaceResult r;
  if (indirect) {
    const Eigen::MatrixXd reference = ReadColumns(table, reference_names, "reference");
    const double mismatch = (u - reference - y).cwiseAbs().maxCoeff();
    if (!(mismatch <= 1e-9 * std::max(1.0, u.cwiseAbs().maxCoeff()))) {
      throw std::invalid_argument("the inputs are not the reference plus the outputs (u = r + y is off by " +
                                  std::to_string(mismatch) + "); indirect-po-moesp needs that loop");
    }
    r = estimation::IdentifyThroughReference(reference, y, Eigen::MatrixXd::Identity(u.cols(), y.cols()), options);
  } else {
    r = estimation::IdentifySubspace(u, y, options);
  }
  estimation::CharacteristicsOptions copt;
  copt.grid_points = grid;
  const estimation::ModelCharacteristics mc = estimation::ComputeModelCharacteristics(r.model, y, copt);
  const Eigen::VectorXcd eig = estimation::SortedEigenvalues(r.model.A);
  const bool has_noise_model = r.noise_model_available;
  const double predictor_radius = estimation::SpectralRadius(r.model.A - r.K * r.model.C);
  const estimation::ResidualTests& rt = r.residual_tests;
  auto or_null = [](const nlohmann::json& j, bool have) { return have ? j : nlohmann::json(nullptr); };

  if (format == OutputFormat::kJson) {
    nlohmann::json j;
    j["method"] = estimation::ToString(options.method);
    j["order"] = r.order;
    j["order_automatic"] = r.order_automatic;
    j["block_rows"] = options.block_rows;
    j["samples"] = u.rows();
    j["A"] = MatrixJson(r.model.A);
    j["B"] = MatrixJson(r.model.B);
    j["C"] = MatrixJson(r.model.C);
    j["D"] = MatrixJson(r.model.D);
    j["K"] = or_null(MatrixJson(r.K), has_noise_model);
    j["innovation_cov"] = or_null(MatrixJson(r.innovation_cov), has_noise_model);
    j["x0"] = VectorJson(r.x0);
    j["predictor_x0"] = or_null(VectorJson(r.predictor_x0), has_noise_model);
    j["singular_values"] = VectorJson(r.singular_values);
    nlohmann::json e = nlohmann::json::array();
    for (Eigen::Index i = 0; i < eig.size(); ++i) e.push_back({eig[i].real(), eig[i].imag()});
    j["eig_A"] = e;
    j["rq_route"] = r.rq_route == estimation::RqRoute::kCholesky ? "cholesky" : "qr";
    j["predictor_spectral_radius"] = or_null(predictor_radius, has_noise_model);
    j["noise_model"] = {{"route", noise_model},
                        {"available", has_noise_model},
                        {"note", r.noise_model_note},
                        {"deterministic", r.deterministic},
                        {"consistent", r.noise_model_consistent},
                        {"innovation_cov_ratio", VectorJson(r.innovation_cov_ratio)},
                        {"lags", rt.lags},
                        {"ljung_box_p", or_null(VectorJson(rt.ljung_box_p), rt.lags > 0)},
                        {"input_correlation_p", or_null(VectorJson(rt.cross_p), rt.lags > 0)}};
    j["characteristics"] = {{"dsigma_B", mc.dsigma_B},
                            {"sigma_G_max", VectorJson(mc.sigma_G_max)},
                            {"omega_at_max", VectorJson(mc.omega_at_max)},
                            {"e_max", mc.e_max}};
    out << j.dump(2) << "\n";
    return 0;
  }
  out << std::setprecision(6);
  out << "method " << estimation::ToString(options.method) << ", " << u.rows() << " samples, " << options.block_rows
      << " block rows, order " << r.order << (r.order_automatic ? " (largest singular-value gap)" : "") << "\n";
  out << "singular values:";
  for (Eigen::Index i = 0; i < r.singular_values.size(); ++i) out << " " << r.singular_values[i];
  out << "\n";
  PrintMatrix(out, "A", r.model.A);
  PrintMatrix(out, "B", r.model.B);
  PrintMatrix(out, "C", r.model.C);
  PrintMatrix(out, "D", r.model.D);
  if (has_noise_model) {
    PrintMatrix(out, "K", r.K);
    PrintMatrix(out, "innovation covariance", r.innovation_cov);
  }
  out << "eigenvalues of A:";
  for (Eigen::Index i = 0; i < eig.size(); ++i) out << " " << eig[i].real() << (eig[i].imag() < 0 ? "" : "+") << eig[i].imag() << "i";
  out << "\n";
  if (!has_noise_model) {
    out << "noise model: " << r.noise_model_note << "\n";
  } else if (r.deterministic) {
    out << "noise model: the data are noise-free (residuals at rounding level): K = 0\n";
  } else {
    out << "spectral radius of A - K C: " << predictor_radius << "\n";
    if (!r.noise_model_note.empty()) out << "noise model: " << r.noise_model_note << "\n";
    out << "innovation covariance / residual power per output:";
    for (Eigen::Index i = 0; i < r.innovation_cov_ratio.size(); ++i) out << " " << r.innovation_cov_ratio[i];
    out << (r.noise_model_consistent ? " (consistent)" : " (INCONSISTENT: Σe is not the covariance of the residuals)")
        << "\n";
    if (rt.lags > 0) {
      out << "residual whiteness (Ljung-Box, " << rt.lags << " lags) p:";
      for (Eigen::Index i = 0; i < rt.ljung_box_p.size(); ++i) out << " " << rt.ljung_box_p[i];
      out << "\nresiduals vs past inputs (" << rt.lags << " lags) p:";
      for (Eigen::Index i = 0; i < rt.cross_p.size(); ++i) out << " " << rt.cross_p[i];
      out << "\n";
    }
  }
  out << "dsigma_B " << mc.dsigma_B << ", sigma_G max";
  for (Eigen::Index i = 0; i < mc.sigma_G_max.size(); ++i) out << " " << mc.sigma_G_max[i];
  out << ", e max " << mc.e_max << "\n";
  return 0;
}

}  // namespace vodoe::cli
