// The tables of `vodoe export`: the numbers of a campaign results file (results/campaign_store.h)
// as rows for pandas, R and MATLAB users — CSV with one header line, or JSON as an array of
// objects — one table at a time:
//
//   runs   one row per flight: campaign, run, design_point, replicate, the factor levels of its
//          run, then every per-flight dataset of /flights of the file (read generically: a
//          dataset added to the store appears without code here), multi-dimensional ones as one
//          column per element, named PATH[i][j] with the labels of the group (attribute axes
//          "x,y,z" for a dimension of that length, terms "N,K,…" likewise) or 0-based indices:
//          noise/fit[x][N], ident/sigma_G_max[0]. Ragged groups (start/count: the Allan
//          deviations, the singular values) and per-flight model groups are left out.
//   anova  one row per campaign, response and ANOVA source, then its Error and Total rows:
//          campaign, response, model ("1way" = main effects, "2way", "full"), transform, source,
//          ss, df, ms, F, p; responses whose ANOVA could not be computed have no rows.
//   bias   doe::NoiseTermBias and doe::IdentificationBias: quantity, method, input, cell, truth,
//          mean, bias, sd, rmse, n, the quantiles of the error (estimate − truth; Hyndman–Fan type 7
//          as numpy.percentile) error_q05, error_q25, error_median, error_q75, error_q95, and the
//          flights of known truth left out: dropped_unstable (unstable identified model),
//          dropped_failed (flight, analysis or identification failed, or no finite value).
//   models doe::RunModelBuildingStudy (chapter 4 re-run on every campaign, against the
//          generator's models): per response, yf level and term — truth, mean, bias, rmse,
//          selected_rate, truth_in_model, mean_when_selected, campaigns; then per response and
//          design cell a row of term "(prediction)" with the cell's label: the re-fitted models'
//          prediction against the cell's true value. rule and split name the selection.
//   cv     doe::CrossValidation of the same models: family ("parametric"), response, yf, scheme
//          ("loo", "kfold"), k, cv_rmse, in_sample_rmse, actual_rmse (against the next campaign),
//          campaigns; then the Kalman predictors (doe::RunPredictorCrossValidation, family
//          "predictor"): response E_abs (eq. 3.70) or E_abs_x … per axis, scheme "flight" (k 1:
//          the predictor of another flight of the cell) or "tav_level" (k = TAV levels: the
//          interpolation fitted without the level), cv_rmse the mean E_abs of the held-out
//          predictors, in_sample_rmse of the flights' own (or the all-level interpolation) on the
//          same flights, actual_rmse of the true model's predictor (the floor; null when unknown
//          or unstable), campaigns the test campaigns, pairs and unstable the (model, flight)
//          pairs averaged and those left out with an unstable held-out predictor (null for
//          parametric rows). Flies the test campaigns again (max_campaigns of them).
//   interpolation doe::RunMatrixInterpolationStudy (eq. 4.71–4.74 re-run on every campaign): per
//          basis ("identified", "output"), TAV level and held_out (0/1) — campaigns,
//          predictor_stable (count) and predictor_stable_rate of A − K C, a_stable_rate,
//          mean_predictor_radius, true_predictor_radius, mean_linear_entries, eig_abs_I_true /
//          _mean / _rmse, compared, median_rel_h2_error, median_rel_h2_noise_error,
//          median_rel_freq_error, threshold.
//
//   ExportTable t = ExportRunsTable("out/results.h5");
//   WriteTableCsv(t, std::cout);
//
// Numbers are written in their shortest round-trip form (what is read back equals the stored
// double); NaN and missing cells are empty CSV fields and JSON null. Campaigns and design points
// are 0-based, as stored in the file and printed in the report; a pooled bias row has
// cell null.
#pragma once

#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/matrix_interpolation_study.h"
#include "doe/model_building_study.h"
#include "doe/predictor_cross_validation.h"

namespace vodoe::results {

// null, an integer, a real or a string.
using ExportCell = std::variant<std::monostate, long long, double, std::string>;

struct ExportTable {
  std::vector<std::string> columns;
  std::vector<std::vector<ExportCell>> rows;  // each of columns.size() cells
};

// The names `vodoe export --table` accepts, in its order: runs, anova, bias, models, cv, interpolation.
const std::vector<std::string>& ExportTableNames();

// Reads the file generically (see above). Throws CampaignFileError (results/campaign_store.h)
// for a file that is not a campaign results file or is damaged.
ExportTable ExportRunsTable(const std::string& results_path);
ExportTable ExportAnovaTable(const doe::CampaignResults& results);
ExportTable ExportBiasTable(const doe::CampaignResults& results);

ExportTable ExportModelsTable(const doe::CampaignResults& results, const doe::ModelBuildingOptions& options = {});
ExportTable ExportCvTable(const doe::CampaignResults& results, const doe::ModelBuildingOptions& options = {},
                          const doe::PredictorCrossValidationOptions& predictor = {});
ExportTable ExportInterpolationTable(const doe::CampaignResults& results,
                                     const doe::MatrixInterpolationStudyOptions& options = {});
// The table called `name` of the results file; throws std::invalid_argument for a name that is
// not one of ExportTableNames, or a table this file (or this version) does not hold.
// `model_building` sets the selection rule and split of the models table, `predictor` the
// predictor rows of the cv table and (its .interpolation) the interpolation table.
ExportTable ExportNamedTable(const std::string& results_path, const std::string& name,
                             const doe::ModelBuildingOptions& model_building = {},
                             const doe::PredictorCrossValidationOptions& predictor = {});

// RFC 4180 CSV: a header line, fields with a comma, quote or line break quoted.
void WriteTableCsv(const ExportTable& table, std::ostream& out);
// Aligned columns for a terminal: a header line, then one line per row; reals with `precision`
// significant digits, NaN and missing cells "-".
void WriteTableText(const ExportTable& table, std::ostream& out, int precision = 6);
// [{"column": value, …}, …], one object per row, columns in table order.
void WriteTableJson(const ExportTable& table, std::ostream& out);

}  // namespace vodoe::results
