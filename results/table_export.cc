#include "results/table_export.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "doe/identification_bias.h"
#include "doe/scenario.h"
#include "results/campaign_store.h"
#include "results/hdf5_checksum.h"
#include "results/hdf5_group_members.h"
#include "results/hdf5_handle.h"

namespace vodoe::results {
namespace {

using Handle = Hdf5Handle<CampaignFileError>;
using Dims = std::vector<hsize_t>;

// One per-flight column read from the file: N cells.
struct Column {
  std::string name;
  std::vector<ExportCell> cells;
};

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) parts.push_back(part);
  return parts;
}

// The string attribute `name` of `object`, or "" when it has none (or it is not a string).
std::string StringAttr(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return "";
  Handle a(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, std::string("cannot open the attribute ") + name);
  Handle type(H5Aget_type(a.get()), H5Tclose, "cannot read an attribute type");
  if (H5Tget_class(type.get()) != H5T_STRING) return "";
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, "cannot make a string type");
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* value = nullptr;
    if (H5Aread(a.get(), mem.get(), &value) < 0) return "";
    std::string s = value ? value : "";
    H5free_memory(value);
    return s;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string s(size, '\0');
  if (H5Aread(a.get(), type.get(), s.data()) < 0) return "";
  return s.substr(0, s.find('\0'));
}

// The labels of each trailing dimension of a dataset of shape dims (dims[0] = flights): the
// group's comma lists `axes`, then `terms`, each used for the first dimension of its length;
// 0-based indices otherwise.
std::vector<std::vector<std::string>> DimensionLabels(hid_t group, const Dims& dims) {
  std::vector<std::vector<std::string>> lists;
  for (const char* attr : {"axes", "terms"}) {
    const std::string text = StringAttr(group, attr);
    if (!text.empty()) lists.push_back(SplitCommas(text));
  }
  std::vector<bool> used(lists.size(), false);
  std::vector<std::vector<std::string>> labels;
  for (std::size_t d = 1; d < dims.size(); ++d) {
    std::vector<std::string> l;
    for (std::size_t k = 0; k < lists.size(); ++k) {
      if (!used[k] && lists[k].size() == dims[d]) {
        l = lists[k];
        used[k] = true;
        break;
      }
    }
    if (l.empty()) {
      for (hsize_t i = 0; i < dims[d]; ++i) l.push_back(std::to_string(i));
    }
    labels.push_back(std::move(l));
  }
  return labels;
}

// The values of a dataset as cells, row-major; integers as integers, reals as reals, strings as
// strings. Empty for any other type (compound, …), which the table leaves out.
std::vector<ExportCell> ReadCells(hid_t set, std::size_t count, const std::string& path, const std::string& dataset) {
  Handle type(H5Dget_type(set), H5Tclose, "The campaign file '" + path + "' has a dataset of unreadable type.");
  std::vector<ExportCell> cells;
  cells.reserve(count);
  const std::string unreadable = "The campaign file '" + path + "' has a dataset '" + dataset + "' that cannot be read.";
  // The reason of the H5Dread that just failed: a checksum that does not match, or damage.
  auto damaged = [&] {
    return CampaignFileError(Hdf5ChecksumFailed() ? "The campaign file '" + path + "' " + ChecksumFailureText(dataset)
                                                  : unreadable);
  };
  switch (H5Tget_class(type.get())) {
    case H5T_INTEGER: {
      std::vector<long long> v(count);
      if (count && H5Dread(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
        throw damaged();
      }
      for (long long x : v) cells.emplace_back(x);
      break;
    }
    case H5T_FLOAT: {
      std::vector<double> v(count);
      if (count && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
        throw damaged();
      }
      for (double x : v) cells.emplace_back(x);
      break;
    }
    case H5T_STRING: {
      if (H5Tis_variable_str(type.get()) > 0) {
        Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, unreadable);
        H5Tset_size(mem.get(), H5T_VARIABLE);
        H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
        std::vector<char*> v(count, nullptr);
        if (count && H5Dread(set, mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) throw damaged();
        for (char* p : v) {
          cells.emplace_back(std::string(p ? p : ""));
          H5free_memory(p);
        }
      } else {
        const std::size_t size = H5Tget_size(type.get());
        std::vector<char> v(count * size);
        if (count && H5Dread(set, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) throw damaged();
        for (std::size_t i = 0; i < count; ++i) {
          std::string s(v.data() + i * size, size);
          cells.emplace_back(s.substr(0, s.find('\0')));
        }
      }
      break;
    }
    default: break;
  }
  return cells;
}

// Every dataset under `group` (relative name `prefix`) whose first dimension is the flight
// count, as columns; ragged groups (they have `start` and `count`) and `models` are skipped.
void CollectColumns(hid_t group, const std::string& prefix, hsize_t flights, const std::string& path,
                    std::vector<Column>& out) {
  const std::vector<std::string> names = Hdf5GroupMembers(group);
  const std::set<std::string> members(names.begin(), names.end());
  if (!prefix.empty() && members.count("start") && members.count("count")) return;
  for (const std::string& name : names) {
    Handle object(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose,
                  "The campaign file '" + path + "' has an unreadable object '" + prefix + name + "' under /flights.");
    const H5I_type_t kind = H5Iget_type(object.get());
    if (kind == H5I_GROUP) {
      if (name != "models") CollectColumns(object.get(), prefix + name + "/", flights, path, out);
      continue;
    }
    if (kind != H5I_DATASET) continue;
    Handle space(H5Dget_space(object.get()), H5Sclose, "The campaign file '" + path + "' has a damaged dataset.");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1) continue;
    Dims dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    if (dims[0] != flights) continue;
    std::size_t per_flight = 1;
    for (std::size_t d = 1; d < dims.size(); ++d) per_flight *= dims[d];
    std::vector<ExportCell> cells = ReadCells(object.get(), flights * per_flight, path, "/flights/" + prefix + name);
    if (cells.empty() && flights > 0) continue;
    const std::vector<std::vector<std::string>> labels = DimensionLabels(group, dims);
    for (std::size_t e = 0; e < per_flight; ++e) {
      Column c;
      c.name = prefix + name;
      std::size_t rest = e, stride = per_flight;
      for (std::size_t d = 1; d < dims.size(); ++d) {
        stride /= dims[d];
        c.name += "[" + labels[d - 1][rest / stride] + "]";
        rest %= stride;
      }
      c.cells.reserve(flights);
      for (hsize_t i = 0; i < flights; ++i) c.cells.push_back(cells[i * per_flight + e]);
      out.push_back(std::move(c));
    }
  }
}

std::string ModelLabel(const std::string& anova_model) {
  if (anova_model == "main") return "1way";
  return anova_model;
}

ExportCell Real(double v) { return ExportCell(v); }

void WriteNumber(std::ostream& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.write(buf, r.ptr - buf);
}

void WriteCsvField(std::ostream& out, const ExportCell& cell) {
  if (const auto* i = std::get_if<long long>(&cell)) {
    out << *i;
  } else if (const auto* d = std::get_if<double>(&cell)) {
    if (std::isnan(*d)) return;  // empty field: pandas reads NaN
    if (std::isinf(*d)) {
      out << (*d > 0 ? "inf" : "-inf");
      return;
    }
    WriteNumber(out, *d);
  } else if (const auto* s = std::get_if<std::string>(&cell)) {
    if (s->find_first_of(",\"\r\n") == std::string::npos) {
      out << *s;
      return;
    }
    out << '"';
    for (char c : *s) {
      if (c == '"') out << '"';
      out << c;
    }
    out << '"';
  }
}

}  // namespace

const std::vector<std::string>& ExportTableNames() {
  static const std::vector<std::string> names = {"runs", "anova", "bias", "models", "cv", "interpolation"};
  return names;
}

ExportTable ExportRunsTable(const std::string& results_path) {
  // ReadCampaignHdf5 checks that this is a whole campaign file and gives the design.
  const doe::CampaignResults results = ReadCampaignHdf5(results_path);
  const hsize_t n = results.flights.size();
  std::vector<Column> columns;
  {
    Handle file(H5Fopen(results_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                "The campaign file '" + results_path + "' cannot be opened.");
    Handle flights(H5Gopen2(file.get(), "/flights", H5P_DEFAULT), H5Gclose,
                   "The campaign file '" + results_path + "' has no /flights group.");
    CollectColumns(flights.get(), "", n, results_path, columns);
  }
  // The keys first, then the factor levels of each flight's run, then the rest in name order.
  const std::vector<std::string> keys = {"campaign", "run", "design_point", "replicate"};
  std::vector<Column> ordered;
  for (const std::string& key : keys) {
    for (Column& c : columns) {
      if (c.name == key) ordered.push_back(std::move(c));
    }
  }
  std::set<std::string> taken;
  for (const Column& c : columns) taken.insert(c.name);
  std::map<int, const doe::DesignRun*> run_of;
  for (const doe::DesignRun& r : results.design.runs) run_of[r.run] = &r;
  for (std::size_t k = 0; k < results.design.factors.size(); ++k) {
    const doe::Factor& factor = results.design.factors[k];
    Column c;
    c.name = taken.count(factor.name) ? factor.name + "_level" : factor.name;
    for (const doe::FlightResult& f : results.flights) {
      const auto it = run_of.find(f.run);
      if (it == run_of.end() || it->second->levels.size() <= k) {
        c.cells.emplace_back(std::monostate{});
      } else if (factor.kind == doe::FactorKind::kQuantitative) {
        c.cells.emplace_back(it->second->levels[k].value);
      } else {
        c.cells.emplace_back(it->second->levels[k].label);
      }
    }
    ordered.push_back(std::move(c));
  }
  for (Column& c : columns) {
    if (!c.name.empty()) ordered.push_back(std::move(c));
  }
  ExportTable t;
  for (const Column& c : ordered) t.columns.push_back(c.name);
  t.rows.resize(n);
  for (hsize_t i = 0; i < n; ++i) {
    t.rows[i].reserve(ordered.size());
    for (const Column& c : ordered) t.rows[i].push_back(c.cells[i]);
  }
  return t;
}

ExportTable ExportAnovaTable(const doe::CampaignResults& results) {
  ExportTable t;
  t.columns = {"campaign", "response", "model", "transform", "source", "ss", "df", "ms", "F", "p", "lambda"};
  const std::string model = ModelLabel(results.anova_model);
  const double nan = std::nan("");
  // Every transform side by side when the run computed them; else the run's own ANOVA.
  std::vector<doe::TransformedAnova> sets = results.anova_transforms;
  if (sets.empty()) sets.push_back({.transform = results.anova_transform, .anova = results.anova});
  for (const doe::TransformedAnova& set : sets) {
    for (const doe::CampaignAnova& c : set.anova) {
      for (const doe::ResponseAnova& r : c.responses) {
        if (!r.ok) continue;
        auto row = [&](const std::string& source, double ss, double df, double ms, double f, double p) {
          t.rows.push_back({ExportCell(static_cast<long long>(c.campaign)), ExportCell(r.response), ExportCell(model),
                            ExportCell(set.transform), ExportCell(source), Real(ss), Real(df), Real(ms), Real(f),
                            Real(p), Real(r.lambda)});
        };
        for (const estimation::AnovaRow& s : r.sources) row(s.name, s.ss, s.df, s.ms, s.f, s.p);
        row("Error", r.residual.ss, r.residual.df, r.residual.ms, nan, nan);
        row("Total", r.total.ss, r.total.df, nan, nan, nan);
      }
    }
  }
  return t;
}

ExportTable ExportBiasTable(const doe::CampaignResults& results) {
  ExportTable t;
  t.columns = {"quantity", "method", "input", "cell", "truth", "mean", "bias", "sd", "rmse", "n",
               "error_q05", "error_q25", "error_median", "error_q75", "error_q95", "dropped_unstable",
               "dropped_failed"};
  std::vector<doe::BiasRow> rows = doe::NoiseTermBias(results);
  for (doe::BiasRow& b : doe::IdentificationBias(results)) rows.push_back(std::move(b));
  for (const doe::BiasRow& b : rows) {
    const doe::SampleQuantiles& q = b.error_quantiles;
    t.rows.push_back({ExportCell(b.quantity), ExportCell(b.method),
                      b.input.empty() ? ExportCell(std::monostate{}) : ExportCell(b.input),
                      b.cell < 0 ? ExportCell(std::monostate{}) : ExportCell(static_cast<long long>(b.cell)),
                      Real(b.truth), Real(b.mean), Real(b.bias), Real(b.sd), Real(b.rmse),
                      ExportCell(static_cast<long long>(b.n)), Real(q.q05), Real(q.q25), Real(q.median), Real(q.q75),
                      Real(q.q95), ExportCell(static_cast<long long>(b.dropped_unstable)),
                      ExportCell(static_cast<long long>(b.dropped_failed))});
  }
  return t;
}

namespace {

// The scenario a simulated campaign was run from (the models and cv tables compare with it).
doe::Scenario ScenarioOf(const doe::CampaignResults& results, const std::string& table) {
  try {
    return doe::LoadScenarioText(results.scenario_text, results.scenario_name);
  } catch (const std::exception& e) {
    throw std::invalid_argument("The table '" + table + "' re-runs the model building of a campaign simulated from a "
                                "scenario, and this file's scenario cannot be read (" + std::string(e.what()) +
                                "); it is not a results file of vodoe run or merge.");
  }
}

}  // namespace

ExportTable ExportModelsTable(const doe::CampaignResults& results, const doe::ModelBuildingOptions& options) {
  const doe::ModelBuildingStudy study = doe::RunModelBuildingStudy(results, ScenarioOf(results, "models"), options);
  ExportTable t;
  t.columns = {"response", "yf", "term", "cell", "truth", "mean", "bias", "rmse", "selected_rate", "truth_in_model",
               "mean_when_selected", "campaigns", "rule", "split"};
  const auto text_or_null = [](const std::string& s) { return s.empty() ? ExportCell(std::monostate{}) : ExportCell(s); };
  const ExportCell rule(study.rule), split = text_or_null(study.split_factor);
  for (const doe::TermRecovery& r : study.terms) {
    t.rows.push_back({ExportCell(r.response), text_or_null(r.split_level), ExportCell(r.term), ExportCell(std::monostate{}),
                      Real(r.truth), Real(r.mean), Real(r.bias), Real(r.rmse), Real(r.selected_rate),
                      study.coefficient_truth_known ? ExportCell(static_cast<long long>(r.truth_in_model))
                                                    : ExportCell(std::monostate{}),
                      Real(r.mean_when_selected), ExportCell(static_cast<long long>(r.campaigns)), rule, split});
  }
  // The re-fitted models' predictions at each design cell: term "(prediction)", cell its label.
  for (const doe::CellPrediction& p : study.cells) {
    t.rows.push_back({ExportCell(p.response), ExportCell(std::monostate{}), ExportCell(std::string("(prediction)")),
                      ExportCell(p.cell), Real(p.truth), Real(p.mean), Real(p.bias), Real(p.rmse),
                      ExportCell(std::monostate{}), ExportCell(std::monostate{}), ExportCell(std::monostate{}),
                      ExportCell(static_cast<long long>(p.campaigns)), rule, split});
  }
  return t;
}

ExportTable ExportCvTable(const doe::CampaignResults& results, const doe::ModelBuildingOptions& options,
                          const doe::PredictorCrossValidationOptions& predictor) {
  const doe::Scenario scenario = ScenarioOf(results, "cv");
  const doe::ModelBuildingStudy study = doe::RunModelBuildingStudy(results, scenario, options);
  ExportTable t;
  t.columns = {"family", "response", "yf", "scheme", "k", "cv_rmse", "in_sample_rmse", "actual_rmse", "campaigns",
               "pairs", "unstable"};
  const ExportCell null{std::monostate{}};
  for (const doe::CrossValidation& v : study.cross_validation) {
    t.rows.push_back({ExportCell(std::string("parametric")), ExportCell(v.response),
                      v.split_level.empty() ? null : ExportCell(v.split_level), ExportCell(v.scheme),
                      ExportCell(static_cast<long long>(v.k)), Real(v.cv_rmse), Real(v.in_sample_rmse), Real(v.actual_rmse),
                      ExportCell(static_cast<long long>(v.campaigns)), null, null});
  }
  // The Kalman predictors (doe/predictor_cross_validation.h): cv_rmse the mean E_abs of the held-out
  // predictors, in_sample_rmse of the in-sample ones on the same flights, actual_rmse of the true
  // model's predictor there (the floor), in m.
  const doe::PredictorCrossValidation pcv = doe::RunPredictorCrossValidation(results, scenario, predictor);
  for (const doe::PredictorValidation& v : pcv.rows) {
    t.rows.push_back({ExportCell(std::string("predictor")), ExportCell(v.response), null, ExportCell(v.scheme),
                      ExportCell(static_cast<long long>(v.k)), Real(v.held_out), Real(v.in_sample), Real(v.truth),
                      ExportCell(static_cast<long long>(v.campaigns)), ExportCell(static_cast<long long>(v.pairs)),
                      ExportCell(static_cast<long long>(v.unstable))});
  }
  return t;
}

ExportTable ExportInterpolationTable(const doe::CampaignResults& results,
                                     const doe::MatrixInterpolationStudyOptions& options) {
  const doe::MatrixInterpolationStudy study =
      doe::RunMatrixInterpolationStudy(results, ScenarioOf(results, "interpolation"), options);
  std::size_t order = 0;
  for (const doe::InterpolationLevel& l : study.levels) order = std::max({order, l.eig_abs_mean.size(), l.eig_abs_true.size()});
  ExportTable t;
  t.columns = {"method", "input", "basis", "tav", "held_out", "campaigns", "predictor_stable", "predictor_stable_rate",
               "a_stable_rate", "mean_predictor_radius", "true_predictor_radius", "mean_linear_entries"};
  for (std::size_t i = 1; i <= order; ++i) {
    for (const char* what : {"true", "mean", "rmse"}) t.columns.push_back("eig_abs_" + std::to_string(i) + "_" + what);
  }
  for (const char* c : {"compared", "median_rel_h2_error", "median_rel_h2_noise_error", "median_rel_freq_error", "threshold"}) {
    t.columns.push_back(c);
  }
  const auto element = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() ? Real(v[i]) : ExportCell(std::monostate{});
  };
  for (const doe::InterpolationLevel& l : study.levels) {
    std::vector<ExportCell> row = {ExportCell(study.method), ExportCell(study.input), ExportCell(l.basis), Real(l.tav),
                                   ExportCell(static_cast<long long>(l.held_out)), ExportCell(static_cast<long long>(l.campaigns)),
                                   ExportCell(static_cast<long long>(l.predictor_stable)), Real(l.predictor_stable_rate),
                                   Real(l.a_stable_rate), Real(l.mean_predictor_radius), Real(l.true_predictor_radius),
                                   Real(l.mean_linear_entries)};
    for (std::size_t i = 0; i < order; ++i) {
      row.push_back(element(l.eig_abs_true, i));
      row.push_back(element(l.eig_abs_mean, i));
      row.push_back(element(l.eig_abs_rmse, i));
    }
    row.push_back(ExportCell(static_cast<long long>(l.compared)));
    row.push_back(Real(l.median_rel_h2_error));
    row.push_back(Real(l.median_rel_h2_noise_error));
    row.push_back(Real(l.median_rel_freq_error));
    row.push_back(Real(study.threshold));
    t.rows.push_back(std::move(row));
  }
  return t;
}

ExportTable ExportNamedTable(const std::string& results_path, const std::string& name,
                             const doe::ModelBuildingOptions& model_building,
                             const doe::PredictorCrossValidationOptions& predictor) {
  if (name == "runs") return ExportRunsTable(results_path);
  if (name == "anova") return ExportAnovaTable(ReadCampaignHdf5(results_path));
  if (name == "bias") return ExportBiasTable(ReadCampaignHdf5(results_path));
  if (name == "models") return ExportModelsTable(ReadCampaignHdf5(results_path), model_building);
  if (name == "cv") return ExportCvTable(ReadCampaignHdf5(results_path), model_building, predictor);
  if (name == "interpolation") return ExportInterpolationTable(ReadCampaignHdf5(results_path), predictor.interpolation);
  throw std::invalid_argument("There is no table '" + name + "'; give one of runs, anova, bias, models, cv, interpolation.");
}

void WriteTableCsv(const ExportTable& table, std::ostream& out) {
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (c) out << ',';
    WriteCsvField(out, ExportCell(table.columns[c]));
  }
  out << '\n';
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out << ',';
      WriteCsvField(out, row[c]);
    }
    out << '\n';
  }
}

void WriteTableText(const ExportTable& table, std::ostream& out, int precision) {
  std::vector<std::vector<std::string>> cells(table.rows.size() + 1);
  cells[0] = table.columns;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    for (const ExportCell& cell : table.rows[r]) {
      std::ostringstream text;
      if (const auto* i = std::get_if<long long>(&cell)) {
        text << *i;
      } else if (const auto* d = std::get_if<double>(&cell)) {
        if (std::isfinite(*d)) {
          text << std::setprecision(precision) << *d;
        } else {
          text << "-";
        }
      } else if (const auto* str = std::get_if<std::string>(&cell)) {
        text << *str;
      } else {
        text << "-";
      }
      cells[r + 1].push_back(text.str());
    }
  }
  std::vector<std::size_t> width(table.columns.size(), 0);
  for (const auto& row : cells) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  for (const auto& row : cells) {
    std::string line;
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      if (c) line += "  ";
      line += row[c] + std::string(width[c] - row[c].size(), ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  }
}

void WriteTableJson(const ExportTable& table, std::ostream& out) {
  // Written by hand rather than through nlohmann::json's dump so that doubles keep their
  // shortest round-trip form and a large table is streamed, not built in memory twice.
  out << "[";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    out << (r ? ",\n " : "\n ") << "{";
    const auto& row = table.rows[r];
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out << ", ";
      out << nlohmann::json(table.columns[c]).dump() << ": ";
      const ExportCell& cell = row[c];
      if (const auto* i = std::get_if<long long>(&cell)) {
        out << *i;
      } else if (const auto* d = std::get_if<double>(&cell)) {
        if (std::isfinite(*d)) {
          WriteNumber(out, *d);
        } else {
          out << "null";
        }
      } else if (const auto* s = std::get_if<std::string>(&cell)) {
        out << nlohmann::json(*s).dump();
      } else {
        out << "null";
      }
    }
    out << "}";
  }
  out << (table.rows.empty() ? "]\n" : "\n]\n");
}

}  // namespace vodoe::results
