#include "results/flight_journal.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "doe/unreadable_file.h"
#include "results/journal_line.h"

namespace vodoe::results {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "vodoe-journal";
// Version 3: every line framed with its CRC-32 (results/journal_line.h), and the flights'
// identifications with K and Σe fitted by prediction error, their checks and the minimum-phase
// truth. Journals of versions 1 and 2 hold flights identified otherwise, which a resume must not
// mix with new ones: they are refused (version 2, the checksums alone, was never released).
constexpr int kVersion = 3;

// JSON has no NaN or infinity (nlohmann would write null and lose which); they become strings.
json Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// Reads a value as an error message would name it: `where` is the key path ("noise[1].fit.n").
double GetDouble(const json& j, const std::string& where) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw JournalError("the value of '" + where + "' is " + j.dump() + ", not a number (or \"nan\", \"inf\", \"-inf\").");
}

const json& Key(const json& j, const char* key, const std::string& where) {
  if (!j.is_object()) throw JournalError("'" + where + "' is " + j.dump() + ", not an object.");
  auto it = j.find(key);
  if (it == j.end()) {
    throw JournalError("the key '" + (where.empty() ? std::string() : where + ".") + key + "' is missing.");
  }
  return *it;
}

std::string Path(const std::string& where, const char* key) { return where.empty() ? key : where + "." + key; }

double D(const json& j, const char* key, const std::string& where) { return GetDouble(Key(j, key, where), Path(where, key)); }

long long I(const json& j, const char* key, const std::string& where) {
  const json& v = Key(j, key, where);
  if (!v.is_number_integer()) throw JournalError("the value of '" + Path(where, key) + "' is " + v.dump() + ", not an integer.");
  return v.get<long long>();
}

bool B(const json& j, const char* key, const std::string& where) {
  const json& v = Key(j, key, where);
  if (!v.is_boolean()) throw JournalError("the value of '" + Path(where, key) + "' is " + v.dump() + ", not true or false.");
  return v.get<bool>();
}

std::string S(const json& j, const char* key, const std::string& where) {
  const json& v = Key(j, key, where);
  if (!v.is_string()) throw JournalError("the value of '" + Path(where, key) + "' is " + v.dump() + ", not a string.");
  return v.get<std::string>();
}

const json& Array(const json& j, const char* key, const std::string& where) {
  const json& v = Key(j, key, where);
  if (!v.is_array()) throw JournalError("the value of '" + Path(where, key) + "' is not an array.");
  return v;
}

json Vec(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(Num(x));
  return a;
}

std::vector<double> GetVec(const json& j, const char* key, const std::string& where) {
  const json& a = Array(j, key, where);
  std::vector<double> v;
  v.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) v.push_back(GetDouble(a[i], Path(where, key) + "[" + std::to_string(i) + "]"));
  return v;
}

template <std::size_t N>
json Arr(const std::array<double, N>& v) {
  return Vec(std::vector<double>(v.begin(), v.end()));
}

template <std::size_t N>
std::array<double, N> GetArr(const json& j, const char* key, const std::string& where) {
  const std::vector<double> v = GetVec(j, key, where);
  if (v.size() != N) {
    throw JournalError("'" + Path(where, key) + "' has " + std::to_string(v.size()) + " values, not " + std::to_string(N) + ".");
  }
  std::array<double, N> a{};
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

json Matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(Num(m(r, c)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Eigen::MatrixXd GetMatrix(const json& j, const char* key, const std::string& where) {
  const json& rows = Array(j, key, where);
  const std::string name = Path(where, key);
  if (rows.empty()) return Eigen::MatrixXd();
  const std::size_t cols = rows[0].is_array() ? rows[0].size() : 0;
  Eigen::MatrixXd m(rows.size(), cols);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!rows[r].is_array() || rows[r].size() != cols) {
      throw JournalError("row " + std::to_string(r) + " of the matrix '" + name + "' is not an array of " +
                         std::to_string(cols) + " numbers like row 0.");
    }
    for (std::size_t c = 0; c < cols; ++c) {
      m(r, c) = GetDouble(rows[r][c], name + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
  }
  return m;
}

json Terms(const estimation::NoiseTerms& t) {
  return {{"n", Num(t.n)}, {"k", Num(t.k)}, {"t_b", Num(t.t_b)}, {"q_b", Num(t.q_b)},
          {"r", Num(t.r)}, {"b", Num(t.b)}, {"f0", Num(t.f0)}};
}

estimation::NoiseTerms GetTerms(const json& j, const std::string& w) {
  return {.n = D(j, "n", w), .k = D(j, "k", w), .t_b = D(j, "t_b", w), .q_b = D(j, "q_b", w),
          .r = D(j, "r", w), .b = D(j, "b", w), .f0 = D(j, "f0", w)};
}

json Errors(const estimation::NoiseTermErrors& e) {
  return {{"n", Num(e.n)}, {"k", Num(e.k)}, {"t_b", Num(e.t_b)}, {"q_b", Num(e.q_b)}, {"r", Num(e.r)}};
}

estimation::NoiseTermErrors GetErrors(const json& j, const std::string& w) {
  estimation::NoiseTermErrors e;
  e.n = D(j, "n", w);
  e.k = D(j, "k", w);
  e.t_b = D(j, "t_b", w);
  e.q_b = D(j, "q_b", w);
  e.r = D(j, "r", w);
  return e;
}

json IdentJson(const doe::IdentResult& id) {
  json eig = json::array();
  for (const std::complex<double>& z : id.eig_A) eig.push_back({Num(z.real()), Num(z.imag())});
  std::vector<double> sv(id.singular_values.data(), id.singular_values.data() + id.singular_values.size());
  return {{"ok", id.ok},
                {"error", id.error},
                {"order", id.order},
                {"A", Matrix(id.A)},
                {"B", Matrix(id.B)},
                {"C", Matrix(id.C)},
                {"K", Matrix(id.K)},
                {"innovation_cov", Matrix(id.innovation_cov)},
                {"singular_values", Vec(sv)},
                {"eig_A", eig},
                {"dsigma_B", Num(id.dsigma_B)},
                {"sigma_G_max", Arr(id.sigma_G_max)},
                {"e_max", Num(id.e_max)},
                {"predictor_abs_mean", Arr(id.predictor_abs_mean)},
                {"predictor_abs_std", Arr(id.predictor_abs_std)},
                {"innovation_cov_ratio", Arr(id.innovation_cov_ratio)},
                {"ljung_box_p", Arr(id.ljung_box_p)},
                {"input_correlation_p", Arr(id.input_correlation_p)},
                {"noise_consistent", id.noise_consistent}};
}

doe::IdentResult GetIdent(const json& id, const std::string& w) {
  doe::IdentResult r;
  r.ok = B(id, "ok", w);
  r.error = S(id, "error", w);
  r.order = static_cast<int>(I(id, "order", w));
  r.A = GetMatrix(id, "A", w);
  r.B = GetMatrix(id, "B", w);
  r.C = GetMatrix(id, "C", w);
  r.K = GetMatrix(id, "K", w);
  r.innovation_cov = GetMatrix(id, "innovation_cov", w);
  const std::vector<double> sv = GetVec(id, "singular_values", w);
  r.singular_values = Eigen::Map<const Eigen::VectorXd>(sv.data(), static_cast<Eigen::Index>(sv.size()));
  const json& eig = Array(id, "eig_A", w);
  for (std::size_t i = 0; i < eig.size(); ++i) {
    const std::string e = w + ".eig_A[" + std::to_string(i) + "]";
    if (!eig[i].is_array() || eig[i].size() != 2) throw JournalError("'" + e + "' is not a pair [re, im].");
    r.eig_A.emplace_back(GetDouble(eig[i][0], e + "[0]"), GetDouble(eig[i][1], e + "[1]"));
  }
  r.dsigma_B = D(id, "dsigma_B", w);
  r.sigma_G_max = GetArr<doe::kAxes>(id, "sigma_G_max", w);
  r.e_max = D(id, "e_max", w);
  r.predictor_abs_mean = GetArr<doe::kAxes>(id, "predictor_abs_mean", w);
  r.predictor_abs_std = GetArr<doe::kAxes>(id, "predictor_abs_std", w);
  r.innovation_cov_ratio = GetArr<doe::kAxes>(id, "innovation_cov_ratio", w);
  r.ljung_box_p = GetArr<doe::kAxes>(id, "ljung_box_p", w);
  r.input_correlation_p = GetArr<doe::kAxes>(id, "input_correlation_p", w);
  r.noise_consistent = B(id, "noise_consistent", w);
  return r;
}

json TruthJson(const doe::StateSpaceTruth& t) {
  return {{"present", t.present}, {"alone", t.alone}, {"tav", Num(t.tav)}, {"generator_input", t.generator_input},
          {"A", Matrix(t.A)}, {"B", Matrix(t.B)}, {"C", Matrix(t.C)}, {"K", Matrix(t.K)},
          {"innovation_cov", Matrix(t.innovation_cov)}, {"K_min_phase", Matrix(t.K_min_phase)},
          {"innovation_cov_min_phase", Matrix(t.innovation_cov_min_phase)}};
}

doe::StateSpaceTruth GetTruth(const json& j, const std::string& w) {
  doe::StateSpaceTruth t;
  t.present = B(j, "present", w);
  t.alone = B(j, "alone", w);
  t.tav = D(j, "tav", w);
  t.generator_input = S(j, "generator_input", w);
  t.A = GetMatrix(j, "A", w);
  t.B = GetMatrix(j, "B", w);
  t.C = GetMatrix(j, "C", w);
  t.K = GetMatrix(j, "K", w);
  t.innovation_cov = GetMatrix(j, "innovation_cov", w);
  t.K_min_phase = GetMatrix(j, "K_min_phase", w);
  t.innovation_cov_min_phase = GetMatrix(j, "innovation_cov_min_phase", w);
  return t;
}

json VariantJson(const doe::IdentVariant& v) {
  return {{"method", v.method}, {"input", v.input}, {"ident", IdentJson(v.ident)}, {"truth_known", v.truth_known},
          {"eig_abs", Vec(v.eig_abs)}, {"eig_abs_true", Vec(v.eig_abs_true)}, {"rel_h2_error", Num(v.rel_h2_error)},
          {"rel_h2_noise_error", Num(v.rel_h2_noise_error)},
          {"rel_h2_noise_error_generator", Num(v.rel_h2_noise_error_generator)}, {"rel_freq_error", Num(v.rel_freq_error)},
          {"dsigma_B_true", Num(v.dsigma_B_true)}, {"sigma_G_max_true", Arr(v.sigma_G_max_true)},
          {"e_max_true", Num(v.e_max_true)}};
}

doe::IdentVariant GetVariant(const json& j, const std::string& w) {
  doe::IdentVariant v;
  v.method = S(j, "method", w);
  v.input = S(j, "input", w);
  if (j.contains("ident")) v.ident = GetIdent(Key(j, "ident", w), w + ".ident");
  v.truth_known = B(j, "truth_known", w);
  v.eig_abs = GetVec(j, "eig_abs", w);
  v.eig_abs_true = GetVec(j, "eig_abs_true", w);
  v.rel_h2_error = D(j, "rel_h2_error", w);
  v.rel_h2_noise_error = D(j, "rel_h2_noise_error", w);
  v.rel_h2_noise_error_generator = D(j, "rel_h2_noise_error_generator", w);
  v.rel_freq_error = D(j, "rel_freq_error", w);
  v.dsigma_B_true = D(j, "dsigma_B_true", w);
  v.sigma_G_max_true = GetArr<doe::kAxes>(j, "sigma_G_max_true", w);
  v.e_max_true = D(j, "e_max_true", w);
  return v;
}

json HeaderJson(const JournalHeader& h) {
  return {{"format", kFormat},          {"version", kVersion},         {"scenario_name", h.scenario_name},
          {"scenario_hash", h.scenario_hash}, {"seed", h.seed},          {"campaigns", h.campaigns},
          {"shard_index", h.shard_index}, {"shard_count", h.shard_count}, {"analysis", h.analysis}};
}

std::string HashHex(std::uint64_t h) {
  std::ostringstream s;
  s << "0x" << std::hex << h;
  return s.str();
}

// Compares the header read back with the one of this run; a difference is an error naming the
// field, both values and the two ways out.
void CheckHeader(const std::string& path, const json& j, const JournalHeader& want) {
  const std::string where = path + ":1";
  auto fail = [&](const std::string& field, const std::string& file_value, const std::string& run_value) {
    throw JournalError(where + ": the journal was written with " + field + " " + file_value + ", this run has " +
                       run_value + "; resume with the same scenario, seed and options, or write to another --out.");
  };
  std::string format;
  try {
    format = S(j, "format", "");
  } catch (const JournalError&) {
    throw JournalError(where + ": the first line is not a vodoe journal header (no \"format\": \"" + kFormat +
                       "\"); use another --out, or run without --resume to start over.");
  }
  if (format != kFormat) {
    throw JournalError(where + ": the format is '" + format + "', not '" + kFormat +
                       "'; use another --out, or run without --resume to start over.");
  }
  try {
    const long long version = I(j, "version", "");
    if (version != kVersion) {
      throw JournalError("the journal version is " + std::to_string(version) + ", this vodoe reads version " +
                         std::to_string(kVersion) +
                         (version < kVersion ? " (an older vodoe identified its flights with another noise model)" : "") +
                         "; run without --resume to start over.");
    }
    const std::string name = S(j, "scenario_name", "");
    if (name != want.scenario_name) fail("scenario_name", "'" + name + "'", "'" + want.scenario_name + "'");
    const json& hash = Key(j, "scenario_hash", "");
    if (!hash.is_number_unsigned() || hash.get<std::uint64_t>() != want.scenario_hash) {
      fail("the scenario text (hash)", hash.is_number_unsigned() ? HashHex(hash.get<std::uint64_t>()) : hash.dump(),
           HashHex(want.scenario_hash));
    }
    const json& seed = Key(j, "seed", "");
    if (!seed.is_number_unsigned() || seed.get<std::uint64_t>() != want.seed) {
      fail("seed", seed.dump(), std::to_string(want.seed));
    }
    const long long campaigns = I(j, "campaigns", "");
    if (campaigns != want.campaigns) fail("campaigns", std::to_string(campaigns), std::to_string(want.campaigns));
    const long long index = I(j, "shard_index", "");
    const long long count = I(j, "shard_count", "");
    if (index != want.shard_index || count != want.shard_count) {
      fail("shard", std::to_string(index) + "/" + std::to_string(count),
           std::to_string(want.shard_index) + "/" + std::to_string(want.shard_count));
    }
    const std::string analysis = S(j, "analysis", "");
    if (analysis != want.analysis) fail("analysis", "'" + analysis + "'", "'" + want.analysis + "'");
  } catch (const JournalError& e) {
    const std::string what = e.what();
    if (what.rfind(where, 0) == 0) throw;
    throw JournalError(where + ": " + what);
  }
}

}  // namespace

std::uint64_t HashText(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;  // FNV prime
  }
  return h;
}

std::string FlightResultToJsonLine(const doe::FlightResult& f) {
  json noise = json::array();
  for (const doe::AxisNoiseResult& a : f.noise) {
    noise.push_back({{"truth", Terms(a.truth)},
                     {"truth_known", a.truth_known},
                     {"fit", Terms(a.fit)},
                     {"se", Errors(a.se)},
                     {"reduced_chi2", Num(a.reduced_chi2)},
                     {"model", estimation::NoiseModelName(a.model)},
                     {"at_bound", a.at_bound},
                     {"chi2", Num(a.chi2)},
                     {"dof", a.dof},
                     {"misfit_threshold", Num(a.misfit_threshold)},
                     {"misfit", a.misfit},
                     {"se_correlated", a.se_correlated},
                     {"aicc", Vec(std::vector<double>(a.aicc.begin(), a.aicc.end()))},
                     {"tau", Vec(a.tau)},
                     {"adev", Vec(a.adev)},
                     {"ci_low", Vec(a.ci_low)},
                     {"ci_high", Vec(a.ci_high)}});
  }
  // nlohmann's json keeps object keys sorted, so the line is a pure function of the flight.
  json j = {{"campaign", f.campaign},
            {"run", f.run},
            {"design_point", f.design_point},
            {"replicate", f.replicate},
            {"status", f.status},
            {"duration", Num(f.duration)},
            {"tracking_rms", Num(f.tracking_rms)},
            {"vo_samples", f.vo_samples},
            {"noise", std::move(noise)},
            {"ident", IdentJson(f.ident)}};
  // The state-space truth and the identification variants (issue 10); older journals lack them.
  if (f.state_space_truth.present) j["state_space_truth"] = TruthJson(f.state_space_truth);
  if (!f.ident_variants.empty()) {
    json variants = json::array();
    for (std::size_t i = 0; i < f.ident_variants.size(); ++i) {
      json v = VariantJson(f.ident_variants[i]);
      if (i == 0) v.erase("ident");  // the primary identification is "ident" itself
      variants.push_back(std::move(v));
    }
    j["ident_variants"] = std::move(variants);
  }
  // The notes (a user's identification method that failed, issue 23); absent when empty, so
  // that journals of before read back as they were written.
  if (!f.notes.empty()) j["notes"] = f.notes;
  // Invalid UTF-8 in an error message (it can quote a file) is replaced rather than thrown on.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

doe::FlightResult FlightResultFromJsonLine(const std::string& line) {
  json j;
  try {
    j = json::parse(line);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e999
    throw JournalError(std::string("the line is not valid JSON (") + e.what() + ").");
  }
  if (!j.is_object()) throw JournalError("the line is not a JSON object.");
  doe::FlightResult f;
  f.campaign = static_cast<int>(I(j, "campaign", ""));
  f.run = static_cast<int>(I(j, "run", ""));
  f.design_point = static_cast<int>(I(j, "design_point", ""));
  f.replicate = static_cast<int>(I(j, "replicate", ""));
  f.status = S(j, "status", "");
  f.duration = D(j, "duration", "");
  f.tracking_rms = D(j, "tracking_rms", "");
  f.vo_samples = static_cast<int>(I(j, "vo_samples", ""));
  const json& noise = Array(j, "noise", "");
  if (noise.size() != doe::kAxes) {
    throw JournalError("'noise' has " + std::to_string(noise.size()) + " axes, not " + std::to_string(doe::kAxes) + ".");
  }
  for (int axis = 0; axis < doe::kAxes; ++axis) {
    const std::string w = "noise[" + std::to_string(axis) + "]";
    const json& a = noise[axis];
    doe::AxisNoiseResult& r = f.noise[axis];
    r.truth = GetTerms(Key(a, "truth", w), w + ".truth");
    r.truth_known = B(a, "truth_known", w);
    r.fit = GetTerms(Key(a, "fit", w), w + ".fit");
    r.se = GetErrors(Key(a, "se", w), w + ".se");
    r.reduced_chi2 = D(a, "reduced_chi2", w);
    // The fit diagnostics of issue 13; a journal written before them has none (defaults kept).
    if (a.contains("model")) {
      try {
        r.model = estimation::ParseNoiseModel(S(a, "model", w));
      } catch (const std::invalid_argument& e) {
        throw JournalError("'" + w + ".model': " + e.what());
      }
      r.at_bound = static_cast<int>(I(a, "at_bound", w));
      r.chi2 = D(a, "chi2", w);
      r.dof = static_cast<int>(I(a, "dof", w));
      r.misfit_threshold = D(a, "misfit_threshold", w);
      r.misfit = B(a, "misfit", w);
      r.se_correlated = B(a, "se_correlated", w);
      const std::vector<double> aicc = GetVec(a, "aicc", w);
      if (aicc.size() != r.aicc.size()) throw JournalError("'" + w + ".aicc' does not have 3 entries.");
      std::copy(aicc.begin(), aicc.end(), r.aicc.begin());
    }
    r.tau = GetVec(a, "tau", w);
    r.adev = GetVec(a, "adev", w);
    r.ci_low = GetVec(a, "ci_low", w);
    r.ci_high = GetVec(a, "ci_high", w);
  }
  f.ident = GetIdent(Key(j, "ident", ""), "ident");
  if (j.contains("state_space_truth")) f.state_space_truth = GetTruth(Key(j, "state_space_truth", ""), "state_space_truth");
  if (j.contains("ident_variants")) {
    const json& variants = Array(j, "ident_variants", "");
    for (std::size_t i = 0; i < variants.size(); ++i) {
      f.ident_variants.push_back(GetVariant(variants[i], "ident_variants[" + std::to_string(i) + "]"));
      if (i == 0) f.ident_variants[0].ident = f.ident;
    }
  }
  if (j.contains("notes")) f.notes = S(j, "notes", "");
  return f;
}

FlightJournal FlightJournal::Open(const std::string& path, const JournalHeader& header, bool resume) {
  return Open(path, header, resume, nullptr);
}

FlightJournal FlightJournal::Open(const std::string& path, const JournalHeader& header, bool resume,
                                  const FlightVisitor& visit) {
  namespace fs = std::filesystem;
  FlightJournal journal;
  journal.path_ = path;
  const std::string header_line =
      FrameJournalLine(HeaderJson(header).dump(-1, ' ', false, json::error_handler_t::replace)) + "\n";

  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (resume && !exists) {
    throw JournalError("There is no journal '" + path + "' to resume; run without --resume to start the campaign.");
  }
  bool fresh = !resume;
  if (resume) {
    // Read line by line (a journal of a long run is hundreds of MB; nothing but the flight being
    // parsed is held). Complete lines end in '\n'; what follows the last one was being written
    // when the process died.
    if (const std::string why = doe::WhyUnreadable(path); !why.empty()) {
      throw JournalError("Cannot open the journal '" + path + "' for reading: " + why + ".");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw JournalError("Cannot open the journal '" + path + "' for reading.");
    std::string line;
    std::getline(in, line);
    if (in.eof()) {  // no '\n' in the whole file
      if (header_line.compare(0, line.size(), line) != 0) {
        throw JournalError(path + ":1: the journal has no complete header line; use another --out, or run without "
                           "--resume to start over.");
      }
      // Killed between creating the file and finishing its header line (this run's header,
      // torn): nothing was recorded, start the file again.
      fresh = true;
    } else {
      const JournalLineFrame head_frame = UnframeJournalLine(line);
      if (head_frame.state == JournalLineState::kMismatch || head_frame.state == JournalLineState::kMalformed) {
        throw JournalError(path + ":1: " + DescribeJournalLineDamage(head_frame) +
                           "; use another --out, or run without --resume to start over.");
      }
      json head;
      try {
        head = json::parse(head_frame.payload);
      } catch (const json::exception&) {  // parse_error, and out_of_range for a number like 1e999
        throw JournalError(path + ":1: the first line is not a vodoe journal header (not JSON); use another --out, or "
                           "run without --resume to start over.");
      }
      CheckHeader(path, head, header);
      // Every line carries its checksum; a line without one is damage.
      if (head_frame.state == JournalLineState::kUnframed) {
        throw JournalError(path + ":1: " + DescribeJournalLineDamage(head_frame) +
                           "; use another --out, or run without --resume to start over.");
      }
      std::uint64_t offset = line.size() + 1;  // of the next line
      std::uint64_t good_end = offset;         // bytes to keep
      std::map<std::pair<int, int>, std::size_t> seen;  // (campaign, run) -> line number
      for (std::size_t number = 2; std::getline(in, line); ++number) {
        const std::uint64_t begin = offset;
        if (in.eof()) break;  // the torn last line: dropped
        offset += line.size() + 1;
        doe::FlightResult flight;
        try {
          const JournalLineFrame frame = UnframeJournalLine(line);
          if (frame.state != JournalLineState::kVerified) {
            throw JournalError(DescribeJournalLineDamage(frame) + ".");
          }
          flight = FlightResultFromJsonLine(std::string(frame.payload));
        } catch (const JournalError& e) {
          if (in.peek() == std::char_traits<char>::eof()) {
            // The last line is complete but damaged: the write was torn after its newline
            // reached the file before the rest did (possible after a power loss). Drop it too.
            break;
          }
          throw JournalError(path + ":" + std::to_string(number) + ": " + e.what() +
                             " The journal is damaged in the middle; remove that line to fly the flight again.");
        }
        if (flight.campaign < 0 || flight.campaign >= header.campaigns) {
          throw JournalError(path + ":" + std::to_string(number) + ": the flight has campaign " +
                             std::to_string(flight.campaign) + ", outside the " + std::to_string(header.campaigns) +
                             " campaigns of the header; remove that line.");
        }
        const auto [it, inserted] = seen.emplace(std::make_pair(flight.campaign, flight.run), number);
        if (!inserted) {
          throw JournalError(path + ":" + std::to_string(number) + ": the flight of campaign " +
                             std::to_string(flight.campaign) + ", run " + std::to_string(flight.run) +
                             " is listed twice (first on line " + std::to_string(it->second) +
                             "); remove one of the two lines.");
        }
        if (visit) {
          visit(flight, begin);
        } else {
          journal.finished_.push_back(std::move(flight));
        }
        good_end = offset;
      }
      in.close();
      journal.size_ = good_end;
      if (good_end < fs::file_size(path, ec) && !ec) {
        fs::resize_file(path, good_end, ec);
        if (ec) {
          throw JournalError("Cannot truncate the torn last line of the journal '" + path + "' (" + ec.message() + ").");
        }
      }
    }
  }
  journal.out_.open(path, fresh ? (std::ios::binary | std::ios::trunc) : (std::ios::binary | std::ios::app));
  if (!journal.out_) {
    throw JournalError("Cannot open the journal '" + path + "' for writing; check that its directory exists and is writable.");
  }
  if (fresh) {
    journal.out_ << header_line << std::flush;
    if (!journal.out_) throw JournalError("Writing the header of the journal '" + path + "' failed.");
    journal.size_ = header_line.size();
  }
  return journal;
}

std::uint64_t FlightJournal::Append(const doe::FlightResult& flight) {
  std::string line = FrameJournalLine(FlightResultToJsonLine(flight));
  line += '\n';
  std::lock_guard<std::mutex> lock(*mutex_);
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  out_.flush();
  if (!out_) {
    throw JournalError("Appending the flight of campaign " + std::to_string(flight.campaign) + ", run " +
                       std::to_string(flight.run) + " to the journal '" + path_ + "' failed (is the disk full?).");
  }
  const std::uint64_t at = size_;
  size_ += line.size();
  return at;
}

FlightJournalReader::FlightJournalReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw JournalError("Cannot open the journal '" + path + "' for reading.");
}

doe::FlightResult FlightJournalReader::ReadAt(std::uint64_t offset) {
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  if (!in_ || !std::getline(in_, line_)) {
    throw JournalError("Cannot read the flight at byte " + std::to_string(offset) + " of the journal '" + path_ + "'.");
  }
  try {
    // Open verified the lines it read back and Append framed the rest; a line that fails here
    // changed on disk since.
    const JournalLineFrame frame = UnframeJournalLine(line_);
    if (frame.state == JournalLineState::kMismatch || frame.state == JournalLineState::kMalformed) {
      throw JournalError(DescribeJournalLineDamage(frame) + ".");
    }
    return FlightResultFromJsonLine(std::string(frame.payload));
  } catch (const JournalError& e) {
    throw JournalError(path_ + ": the line at byte " + std::to_string(offset) + ": " + e.what());
  }
}

}  // namespace vodoe::results
