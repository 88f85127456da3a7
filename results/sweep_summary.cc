#include "results/sweep_summary.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <hdf5.h>

#include "doe/flight_setup.h"
#include "estimation/subspace/model_characteristics.h"
#include "results/atomic_file.h"
#include "results/hdf5_checksum.h"
#include "results/hdf5_file_image.h"
#include "results/hdf5_handle.h"
#include "results/report_statistics.h"

namespace vodoe::results {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string TruthWord(TruthEffect t) {
  switch (t) {
    case TruthEffect::kActive: return "active";
    case TruthEffect::kNull: return "null";
    case TruthEffect::kUnknown: break;
  }
  return "unknown";
}

// The true model characteristics (Δσ_B, σ_G1..3 max) per design point, when the state-space
// model is the only error component (then it is what the identification estimates); empty
// otherwise. e_max depends on the flight's samples and has no truth.
std::map<int, std::array<double, 4>> TrueCharacteristics(const doe::SweepVariant& v) {
  std::map<int, std::array<double, 4>> truth;
  const doe::ErrorModelSection& em = v.scenario.simulation.error_model;
  if (!em.use_state_space || em.use_noise || em.use_physical) return truth;
  try {
    for (const doe::DesignRun& run : v.design.runs) {
      if (truth.count(run.design_point)) continue;
      const sim::StateSpaceMatrices m = doe::MakeFlightSpec(v.scenario, v.design, run).error.state_space;
      estimation::StateSpaceModel model{m.A, m.B, m.C, Eigen::MatrixXd::Zero(m.C.rows(), m.B.cols())};
      const estimation::ModelCharacteristics mc = estimation::ComputeModelCharacteristics(model, Eigen::MatrixXd(), {});
      std::array<double, 4> t{mc.dsigma_B, kNaN, kNaN, kNaN};
      for (int k = 0; k < 3 && k < mc.sigma_G_max.size(); ++k) t[static_cast<std::size_t>(k) + 1] = mc.sigma_G_max[k];
      truth[run.design_point] = t;
    }
  } catch (const std::exception&) {
    truth.clear();  // a model the generator could not use either: no truth to compare with
  }
  return truth;
}

// The error statistics of response `j` over the variant's flights (see the header).
void ResponseError(const doe::CampaignResults& r, std::size_t j, const std::map<int, std::array<double, 4>>& model_truth,
                   SweepRow& row) {
  const std::size_t noise_responses = doe::ResponseNames(r.noise_model).size() - 5;
  std::vector<double> values, errors, relative;
  for (const doe::FlightResult& f : r.flights) {
    if (!FlightCompleted(f)) continue;
    const double v = doe::ResponseValue(f, r.noise_model, j);
    if (!std::isfinite(v)) continue;
    values.push_back(v);
    double truth = kNaN;
    if (j < noise_responses) {
      const doe::AxisNoiseResult& axis = f.noise[j % doe::kAxes];
      if (!axis.truth_known) continue;
      truth = NoiseTermValue(axis.truth, NoiseTermNames(r.noise_model)[j / doe::kAxes]);
    } else if (j - noise_responses < 4) {
      const auto it = model_truth.find(f.design_point);
      if (it == model_truth.end()) continue;
      truth = it->second[j - noise_responses];
    }
    if (!std::isfinite(truth)) continue;
    errors.push_back(v - truth);
    if (truth > 0.0) relative.push_back(v / truth - 1.0);
  }
  row.flights = static_cast<int>(values.size());
  const Moments m = SummarizeValues(values);
  row.mean = m.mean;
  row.sd = m.sd;
  const Moments e = SummarizeValues(errors), re = SummarizeValues(relative);
  row.bias = e.mean;
  row.rmse = e.rms;
  row.rel_bias = re.mean;
  row.rel_rmse = re.rms;
}

std::string Csv(double x) {
  if (!std::isfinite(x)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// ---- HDF5 --------------------------------------------------------------------------------

using Handle = Hdf5Handle<std::runtime_error>;

class H5Out {
 public:
  explicit H5Out(std::string path) : path_(std::move(path)) {}
  std::string Why(const std::string& what) const {
    return "Cannot write the sweep summary '" + path_ + "': HDF5 could not " + what + ".";
  }
  Handle Group(hid_t parent, const char* name) const {
    return Handle(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                  Why(std::string("create the group '") + name + "'"));
  }
  void Data(hid_t parent, const char* name, hid_t file_type, hid_t mem_type, const std::vector<hsize_t>& dims,
            const void* values) const {
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                 Why(std::string("shape '") + name + "'"));
    Handle creation(ChecksummedDatasetCreation(file_type, dims), H5Pclose, Why(std::string("lay out '") + name + "'"));
    Handle set(H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, creation.get(), H5P_DEFAULT), H5Dclose,
               Why(std::string("create '") + name + "'"));
    hsize_t count = 1;
    for (hsize_t d : dims) count *= d;
    if (count > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0) {
      throw std::runtime_error(Why(std::string("write '") + name + "' (is the disk full?)"));
    }
  }
  Handle StringType() const {
    Handle t(H5Tcopy(H5T_C_S1), H5Tclose, Why("make a string type"));
    H5Tset_size(t.get(), H5T_VARIABLE);
    H5Tset_cset(t.get(), H5T_CSET_UTF8);
    return t;
  }
  void Strings(hid_t parent, const char* name, const std::vector<hsize_t>& dims, const std::vector<std::string>& v) const {
    const Handle type = StringType();
    std::vector<const char*> p;
    for (const std::string& s : v) p.push_back(s.c_str());
    Data(parent, name, type.get(), type.get(), dims, p.data());
  }
  void Doubles(hid_t parent, const char* name, const std::vector<double>& v) const {
    Data(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {v.size()}, v.data());
  }
  void Ints(hid_t parent, const char* name, const std::vector<int>& v) const {
    Data(parent, name, H5T_STD_I32LE, H5T_NATIVE_INT, {v.size()}, v.data());
  }
  void Attr(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, const void* value) const {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, Why("make a scalar"));
    Handle a(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             Why(std::string("create the attribute '") + name + "'"));
    if (H5Awrite(a.get(), mem_type, value) < 0) throw std::runtime_error(Why(std::string("write '") + name + "'"));
  }
  void AttrInt(hid_t obj, const char* name, long long v) const { Attr(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &v); }
  void AttrString(hid_t obj, const char* name, const std::string& v) const {
    const Handle type = StringType();
    const char* p = v.c_str();
    Attr(obj, name, type.get(), type.get(), &p);
  }

 private:
  std::string path_;
};

}  // namespace

SweepSummary SummarizeSweep(const doe::Sweep& sweep, const std::vector<doe::CampaignResults>& results) {
  if (results.size() != sweep.variants.size()) {
    throw std::invalid_argument("The sweep has " + std::to_string(sweep.variants.size()) + " variants but " +
                                std::to_string(results.size()) + " results were given; one per variant is needed.");
  }
  SweepSummary s;
  s.scenario = sweep.name;
  s.zip = sweep.zip;
  s.axes = sweep.axes;
  s.campaigns = results.empty() ? 0 : results.front().campaigns;
  for (std::size_t v = 0; v < results.size(); ++v) {
    const doe::SweepVariant& variant = sweep.variants[v];
    const doe::CampaignResults& r = results[v];
    if (r.scenario_text != variant.scenario.text) {
      throw std::invalid_argument("The results given for the sweep variant " + variant.name + " (scenario '" +
                                  r.scenario_name + "') were not run from that variant's scenario.");
    }
    SweepVariantInfo info;
    info.name = variant.name;
    info.values = variant.values;
    info.seed = variant.scenario.seed;
    info.alpha = variant.scenario.analysis.anova.alpha;
    info.flights = static_cast<int>(r.flights.size());
    for (const doe::FlightResult& f : r.flights) {
      info.not_completed += !FlightCompleted(f);
      info.ident_failed += !f.ident.ok;
    }
    s.variants.push_back(info);
    RejectionTable table = RejectionRates(r, info.alpha);
    AddNullSourceChecks(r, table, &variant.scenario);
    const std::map<int, std::array<double, 4>> model_truth = TrueCharacteristics(variant);
    for (std::size_t j = 0; j < table.responses.size(); ++j) {
      SweepRow base;
      base.variant = static_cast<int>(v);
      base.response = table.responses[j];
      ResponseError(r, j, model_truth, base);
      bool any = false;
      for (std::size_t k = 0; k < table.sources.size(); ++k) {
        const RejectionRate& cell = table.At(j, k);
        if (cell.rejected.trials == 0) continue;
        SweepRow row = base;
        row.source = cell.source;
        row.truth = TruthWord(cell.truth);
        row.analysed = cell.rejected.trials;
        row.rejected = cell.rejected.successes;
        row.power = cell.rejected.rate;
        row.mc_se = cell.rejected.se;
        row.power_low = cell.rejected.low;
        row.power_high = cell.rejected.high;
        if (cell.null_check.computed) {
          row.null_cause = doe::NullSourceCauseName(cell.null_check.cause);
          row.calibration = cell.null_check.calibration;
          row.artefact_z = cell.null_check.artefact.z;
        }
        s.rows.push_back(row);
        any = true;
      }
      if (!any) {
        base.truth = "unknown";
        base.power = base.mc_se = base.power_low = base.power_high = kNaN;
        s.rows.push_back(base);
      }
    }
  }
  return s;
}

std::string SweepSummaryCsv(const SweepSummary& s) {
  std::ostringstream out;
  out << "variant";
  for (const doe::SweepAxis& a : s.axes) out << "," << CsvText(a.label);
  out << ",response,source,truth,analysed,rejected,power,mc_se,power_low,power_high,flights,mean,sd,bias,rmse,"
         "rel_bias,rel_rmse,null_cause,calibration,artefact_z\n";
  for (const SweepRow& r : s.rows) {
    const SweepVariantInfo& v = s.variants[static_cast<std::size_t>(r.variant)];
    out << CsvText(v.name);
    for (const std::string& value : v.values) out << "," << CsvText(value);
    out << "," << r.response << "," << CsvText(r.source) << "," << r.truth << "," << r.analysed << "," << r.rejected
        << "," << Csv(r.power) << "," << Csv(r.mc_se) << "," << Csv(r.power_low) << "," << Csv(r.power_high) << ","
        << r.flights << "," << Csv(r.mean) << "," << Csv(r.sd) << "," << Csv(r.bias) << "," << Csv(r.rmse) << ","
        << Csv(r.rel_bias) << "," << Csv(r.rel_rmse) << "," << CsvText(r.null_cause) << "," << Csv(r.calibration) << ","
        << Csv(r.artefact_z) << "\n";
  }
  return out.str();
}

void WriteSweepSummaryCsv(const std::string& path, const SweepSummary& summary) {
  WriteFileAtomically(path, SweepSummaryCsv(summary), "the sweep summary");
}

void WriteSweepSummaryHdf5(const std::string& path, const SweepSummary& s) {
  const std::string partial = path + ".partial";
  PreparePartialPath(partial);  // a planted symbolic link there is refused, never followed
  {
    const H5Out w(path);
    // Built in memory and written with one checked write (results/hdf5_file_image.h): a full disk
    // is one error line, not a failure inside HDF5's flush and its exit-time cleanup.
    Handle file(CreateInMemoryHdf5(), H5Fclose, "Cannot create the sweep summary '" + path + "' in memory.");
    const hid_t f = file.get();
    w.AttrString(f, "format", "vodoe-sweep-summary");
    w.AttrInt(f, "version", 1);
    w.AttrString(f, "scenario_name", s.scenario);
    w.AttrInt(f, "zip", s.zip ? 1 : 0);
    w.AttrInt(f, "campaigns", s.campaigns);
    {
      Handle g = w.Group(f, "axes");
      std::vector<std::string> keys, labels;
      for (const doe::SweepAxis& a : s.axes) {
        keys.push_back(a.key);
        labels.push_back(a.label);
      }
      w.Strings(g.get(), "key", {keys.size()}, keys);
      w.Strings(g.get(), "label", {labels.size()}, labels);
    }
    {
      Handle g = w.Group(f, "variants");
      std::vector<std::string> names, values;
      std::vector<unsigned long long> seeds;
      std::vector<double> alpha;
      std::vector<int> flights, not_completed, ident_failed;
      for (const SweepVariantInfo& v : s.variants) {
        names.push_back(v.name);
        values.insert(values.end(), v.values.begin(), v.values.end());
        seeds.push_back(v.seed);
        alpha.push_back(v.alpha);
        flights.push_back(v.flights);
        not_completed.push_back(v.not_completed);
        ident_failed.push_back(v.ident_failed);
      }
      w.Strings(g.get(), "name", {names.size()}, names);
      w.Strings(g.get(), "values", {s.variants.size(), s.axes.size()}, values);
      w.Data(g.get(), "seed", H5T_STD_U64LE, H5T_NATIVE_ULLONG, {seeds.size()}, seeds.data());
      w.Doubles(g.get(), "alpha", alpha);
      w.Ints(g.get(), "flights", flights);
      w.Ints(g.get(), "not_completed", not_completed);
      w.Ints(g.get(), "ident_failed", ident_failed);
    }
    {
      Handle g = w.Group(f, "rows");
      std::vector<int> variant, analysed, rejected, flights;
      std::vector<std::string> response, source, truth, null_cause;
      std::vector<double> power, mc_se, low, high, mean, sd, bias, rmse, rel_bias, rel_rmse, calibration, artefact_z;
      for (const SweepRow& r : s.rows) {
        variant.push_back(r.variant);
        response.push_back(r.response);
        source.push_back(r.source);
        truth.push_back(r.truth);
        analysed.push_back(r.analysed);
        rejected.push_back(r.rejected);
        power.push_back(r.power);
        mc_se.push_back(r.mc_se);
        low.push_back(r.power_low);
        high.push_back(r.power_high);
        flights.push_back(r.flights);
        mean.push_back(r.mean);
        sd.push_back(r.sd);
        bias.push_back(r.bias);
        rmse.push_back(r.rmse);
        rel_bias.push_back(r.rel_bias);
        rel_rmse.push_back(r.rel_rmse);
        null_cause.push_back(r.null_cause);
        calibration.push_back(r.calibration);
        artefact_z.push_back(r.artefact_z);
      }
      const hsize_t n = s.rows.size();
      w.Ints(g.get(), "variant", variant);
      w.Strings(g.get(), "response", {n}, response);
      w.Strings(g.get(), "source", {n}, source);
      w.Strings(g.get(), "truth", {n}, truth);
      w.Ints(g.get(), "analysed", analysed);
      w.Ints(g.get(), "rejected", rejected);
      w.Doubles(g.get(), "power", power);
      w.Doubles(g.get(), "mc_se", mc_se);
      w.Doubles(g.get(), "power_low", low);
      w.Doubles(g.get(), "power_high", high);
      w.Ints(g.get(), "flights", flights);
      w.Doubles(g.get(), "mean", mean);
      w.Doubles(g.get(), "sd", sd);
      w.Doubles(g.get(), "bias", bias);
      w.Doubles(g.get(), "rmse", rmse);
      w.Doubles(g.get(), "rel_bias", rel_bias);
      w.Doubles(g.get(), "rel_rmse", rel_rmse);
      w.Strings(g.get(), "null_cause", {n}, null_cause);
      w.Doubles(g.get(), "calibration", calibration);
      w.Doubles(g.get(), "artefact_z", artefact_z);
    }
    const std::string error = WriteHdf5Image(f, partial);
    if (!error.empty()) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw std::runtime_error("Cannot write the sweep summary '" + path + "': writing '" + partial + "' failed (" +
                               error + ").");
    }
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw std::runtime_error("Cannot rename '" + partial + "' to '" + path + "' (" + ec.message() + ").");
}

}  // namespace vodoe::results
