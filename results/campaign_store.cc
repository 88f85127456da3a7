#include "results/campaign_store.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include <hdf5.h>

#include "doe/flight_analysis.h"
#include "doe/fractional_factorial.h"
#include "doe/unreadable_file.h"
#include "results/atomic_file.h"
#include "results/dataset_units.h"
#include "results/hdf5_checksum.h"
#include "results/hdf5_handle.h"

namespace vodoe::results {

namespace {

constexpr const char* kFormat = "vodoe-campaign";
constexpr int kVersion = 1;
constexpr int kTerms = 5;  // N, K, T_B, Q_B, R
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Dims = std::vector<hsize_t>;

// Turns HDF5's automatic error printing off for the duration of one call and restores what the
// caller had: failures become CampaignFileErrors, not a stack dump on stderr.
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

using Handle = Hdf5Handle<CampaignFileError>;

Handle StringType(const std::string& path) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "HDF5 could not create a string type for '" + path + "'.");
  if (H5Tset_size(t.get(), H5T_VARIABLE) < 0 || H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0) {
    throw CampaignFileError("HDF5 could not make a UTF-8 variable-length string type for '" + path + "'.");
  }
  return t;
}

std::string DimsText(const Dims& dims) {
  if (dims.empty()) return "a scalar";
  std::string s;
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return s;
}

std::size_t Count(const Dims& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

// ---- writing ---------------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::string path) : path_(std::move(path)) {}

  const std::string& path() const { return path_; }

  // The design's factors, whose units some datasets of /design carry (results/dataset_units.h).
  void SetFactors(const doe::Design& d) {
    factor_names_.clear();
    factor_units_.clear();
    for (const doe::Factor& f : d.factors) {
      factor_names_.push_back(f.name);
      factor_units_.push_back(f.unit);
    }
  }
  // The units and frame attributes of a dataset just created, from the one schema
  // (results/dataset_units.h); a dataset the schema does not know gets none, and
  // tests/cli/file_conventions_check.py, which walks whole files, names it.
  void Units(hid_t set) const {
    char name[512];
    const ssize_t length = H5Iget_name(set, name, sizeof name);
    if (length <= 0 || static_cast<std::size_t>(length) >= sizeof name) return;
    const std::optional<DatasetUnits> u = CampaignDatasetUnits(name, factor_names_, factor_units_);
    if (!u) return;
    AttrString(set, "units", u->units);
    if (!u->frame.empty()) AttrString(set, "frame", u->frame);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw CampaignFileError("Cannot write the campaign file '" + path_ + "': HDF5 could not " + what + ".");
  }
  // A failed write, flush or sync of PATH.partial: the system's reason when HDF5 left one in
  // errno (the caller clears it before the call), e.g. "No space left on device".
  [[noreturn]] void FailWrite(const std::string& what) const {
    const int error = errno;
    if (error != 0) {
      throw CampaignFileError("Cannot write the campaign file '" + path_ + "': writing '" + path_ + ".partial' failed (" +
                              std::strerror(error) + ").");
    }
    Fail(what + " (is the disk full?)");
  }

  Handle Group(hid_t parent, const std::string& name) const {
    return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                  "Cannot write the campaign file '" + path_ + "': HDF5 could not create the group '" + name + "'.");
  }

  void Data(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type, const Dims& dims,
            const void* values) const {
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                 "Cannot write the campaign file '" + path_ + "': HDF5 could not create the shape of '" + name + "'.");
    Handle creation(ChecksummedDatasetCreation(file_type, dims), H5Pclose,
                    "Cannot write the campaign file '" + path_ + "': HDF5 could not lay out '" + name + "'.");
    Handle set(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, creation.get(), H5P_DEFAULT),
               H5Dclose, "Cannot write the campaign file '" + path_ + "': HDF5 could not create '" + name + "'.");
    Units(set.get());
    errno = 0;
    if (Count(dims) > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0) {
      FailWrite("write '" + name + "'");
    }
  }

  void Doubles(hid_t parent, const std::string& name, const Dims& dims, const std::vector<double>& v) const {
    Data(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, v.data());
  }
  void Ints(hid_t parent, const std::string& name, const Dims& dims, const std::vector<int>& v) const {
    Data(parent, name, H5T_STD_I32LE, H5T_NATIVE_INT, dims, v.data());
  }
  void Flags(hid_t parent, const std::string& name, const Dims& dims, const std::vector<signed char>& v) const {
    Data(parent, name, H5T_STD_I8LE, H5T_NATIVE_SCHAR, dims, v.data());
  }
  void Strings(hid_t parent, const std::string& name, const Dims& dims, const std::vector<std::string>& v) const {
    Handle type = StringType(path_);
    std::vector<const char*> ptrs;
    ptrs.reserve(v.size());
    for (const std::string& s : v) ptrs.push_back(s.c_str());
    Data(parent, name, type.get(), type.get(), dims, ptrs.data());
  }

  void Attr(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, const void* value) const {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "Cannot write the campaign file '" + path_ + "'.");
    Handle a(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             "Cannot write the campaign file '" + path_ + "': HDF5 could not create the attribute '" + name + "'.");
    if (H5Awrite(a.get(), mem_type, value) < 0) Fail(std::string("write the attribute '") + name + "'");
  }
  void AttrInt(hid_t obj, const char* name, long long v) const { Attr(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &v); }
  void AttrUInt64(hid_t obj, const char* name, unsigned long long v) const {
    Attr(obj, name, H5T_STD_U64LE, H5T_NATIVE_ULLONG, &v);
  }
  void AttrString(hid_t obj, const char* name, const std::string& v) const {
    Handle type = StringType(path_);
    const char* p = v.c_str();
    Attr(obj, name, type.get(), type.get(), &p);
  }

 private:
  std::string path_;
  std::vector<std::string> factor_names_, factor_units_;
};

const char* KindName(doe::FactorKind kind) {
  return kind == doe::FactorKind::kQuantitative ? "quantitative" : "qualitative";
}

std::array<double, kTerms> TermValues(const estimation::NoiseTerms& t) { return {t.n, t.k, t.t_b, t.q_b, t.r}; }
std::array<double, kTerms> TermValues(const estimation::NoiseTermErrors& e) { return {e.n, e.k, e.t_b, e.q_b, e.r}; }

void WriteDesign(const Writer& w, hid_t file, const doe::Design& d) {
  Handle g = w.Group(file, "design");
  w.AttrInt(g.get(), "design_points", d.design_points);
  const hsize_t nf = d.factors.size(), nr = d.runs.size();
  std::vector<std::string> names, units, kinds;
  for (const doe::Factor& f : d.factors) {
    if (f.name.empty() || f.name.find('/') != std::string::npos || f.name == ".") {
      throw CampaignFileError("The factor name '" + f.name +
                              "' cannot name an HDF5 group; rename the factor in the scenario (no '/').");
    }
    names.push_back(f.name);
    units.push_back(f.unit);
    kinds.push_back(KindName(f.kind));
  }
  w.Strings(g.get(), "factor_names", {nf}, names);
  w.Strings(g.get(), "factor_units", {nf}, units);
  w.Strings(g.get(), "factor_kinds", {nf}, kinds);
  w.Strings(g.get(), "block_words", {d.block_words.size()}, d.block_words);
  {
    Handle factors = w.Group(g.get(), "factors");
    for (std::size_t i = 0; i < d.factors.size(); ++i) {
      const doe::Factor& f = d.factors[i];
      Handle fg = w.Group(factors.get(), f.name);
      w.AttrInt(fg.get(), "index", static_cast<long long>(i));
      w.Strings(fg.get(), "labels", {f.labels.size()}, f.labels);
      w.Doubles(fg.get(), "values", {f.values.size()}, f.values);
    }
  }
  std::vector<int> run, std_order, order, block, point, replicate, level_index;
  std::vector<signed char> center;
  std::vector<double> level_value;
  std::vector<std::string> level_label;
  for (const doe::DesignRun& r : d.runs) {
    run.push_back(r.run);
    std_order.push_back(r.std_order);
    order.push_back(r.order);
    block.push_back(r.block);
    point.push_back(r.design_point);
    replicate.push_back(r.replicate);
    center.push_back(r.center ? 1 : 0);
    if (r.levels.size() != nf) {
      throw CampaignFileError("Run " + std::to_string(r.run) + " of the design has " + std::to_string(r.levels.size()) +
                              " factor settings for " + std::to_string(nf) + " factors; the design is inconsistent.");
    }
    for (const doe::FactorSetting& s : r.levels) {
      level_index.push_back(s.level_index);
      level_value.push_back(s.value);
      level_label.push_back(s.label);
    }
  }
  w.Ints(g.get(), "run", {nr}, run);
  w.Ints(g.get(), "std_order", {nr}, std_order);
  w.Ints(g.get(), "order", {nr}, order);
  w.Ints(g.get(), "block", {nr}, block);
  w.Ints(g.get(), "design_point", {nr}, point);
  w.Ints(g.get(), "replicate", {nr}, replicate);
  w.Flags(g.get(), "center", {nr}, center);
  w.Ints(g.get(), "level_index", {nr, nf}, level_index);
  w.Doubles(g.get(), "level_value", {nr, nf}, level_value);
  w.Strings(g.get(), "level_label", {nr, nf}, level_label);
  if (d.fraction) {
    const doe::FractionStructure& s = *d.fraction;
    Handle fr = w.Group(g.get(), "fraction");
    w.AttrInt(fr.get(), "k", s.k);
    w.AttrInt(fr.get(), "p", s.p);
    w.AttrInt(fr.get(), "resolution", s.resolution);
    std::vector<int> factor, base, sign;
    for (const doe::Generator& gen : s.generators) {
      factor.push_back(gen.factor);
      base.push_back(static_cast<int>(gen.base));
      sign.push_back(gen.sign);
    }
    const hsize_t p = s.generators.size();
    w.Ints(fr.get(), "generator_factor", {p}, factor);
    w.Ints(fr.get(), "generator_base", {p}, base);
    w.Ints(fr.get(), "generator_sign", {p}, sign);
    w.Strings(fr.get(), "generator_text", {s.generator_text.size()}, s.generator_text);
    w.Strings(fr.get(), "defining_relation", {s.defining_relation.size()}, s.defining_relation);
  }
}

// The per-flight datasets of /flights, written in batches of rows: the first batch creates every
// group, attribute and dataset (with the layout's total row count), each batch writes its rows
// [offset, offset + batch) as a hyperslab, and the flat values of the ragged arrays are written
// at their own running offsets (`flat_written`, kept across batches by the caller).
class RowWriter {
 public:
  RowWriter(const Writer& w, bool first, hsize_t total, hsize_t offset, std::map<std::string, hsize_t>& flat_written)
      : w_(w), first_(first), total_(total), offset_(offset), flat_written_(flat_written) {}

  bool first() const { return first_; }
  hsize_t offset() const { return offset_; }
  // A flight the file cannot hold as laid out.
  [[noreturn]] void Refuse(const std::string& what) const {
    throw CampaignFileError("Cannot write the campaign file '" + w_.path() + "': " + what);
  }
  const Writer& plain() const { return w_; }

  Handle Group(hid_t parent, const std::string& name) const {
    if (first_) return w_.Group(parent, name);
    return Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose,
                  "Cannot write the campaign file '" + w_.path() + "': HDF5 could not reopen the group '" + name + "'.");
  }
  // Attributes are the first batch's.
  void AttrString(hid_t obj, const char* name, const std::string& v) const {
    if (first_) w_.AttrString(obj, name, v);
  }
  void AttrInt(hid_t obj, const char* name, long long v) const {
    if (first_) w_.AttrInt(obj, name, v);
  }

  // Rows of a per-flight dataset: dims[0] is the batch's row count.
  void Rows(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type, Dims dims, const void* values) const {
    const hsize_t rows = dims[0];
    Dims start(dims.size(), 0);
    start[0] = offset_;
    dims[0] = total_;
    Slab(parent, name, file_type, mem_type, dims, start, rows, values);
  }
  void Doubles(hid_t parent, const std::string& name, const Dims& dims, const std::vector<double>& v) const {
    Rows(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, v.data());
  }
  void Ints(hid_t parent, const std::string& name, const Dims& dims, const std::vector<int>& v) const {
    Rows(parent, name, H5T_STD_I32LE, H5T_NATIVE_INT, dims, v.data());
  }
  void Int64s(hid_t parent, const std::string& name, const Dims& dims, const std::vector<long long>& v) const {
    Rows(parent, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, dims, v.data());
  }
  void Flags(hid_t parent, const std::string& name, const Dims& dims, const std::vector<signed char>& v) const {
    Rows(parent, name, H5T_STD_I8LE, H5T_NATIVE_SCHAR, dims, v.data());
  }
  void Strings(hid_t parent, const std::string& name, const Dims& dims, const std::vector<std::string>& v) const {
    Handle type = StringType(w_.path());
    std::vector<const char*> ptrs;
    ptrs.reserve(v.size());
    for (const std::string& s : v) ptrs.push_back(s.c_str());
    Rows(parent, name, type.get(), type.get(), dims, ptrs.data());
  }

  // The next values of a flat (ragged) dataset of `total` values; `key` names it across batches.
  // Returns the offset they were written at (the start of the batch's first item).
  hsize_t Flat(hid_t parent, const std::string& name, const std::string& key, hsize_t total,
               const std::vector<double>& v) const {
    hsize_t& written = flat_written_[key];
    if (written + v.size() > total) {
      throw CampaignFileError("Cannot write the campaign file '" + w_.path() + "': the flights hold more values of '" +
                              key + "' than its layout (" + std::to_string(total) + ").");
    }
    const hsize_t at = written;
    Slab(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {total}, {at}, v.size(), v.data());
    written += v.size();
    return at;
  }

 private:
  // Creates (first batch) or opens the dataset of shape `full` and writes `rows` rows from `start`.
  void Slab(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type, const Dims& full,
            const Dims& start, hsize_t rows, const void* values) const {
    const std::string prefix = "Cannot write the campaign file '" + w_.path() + "': HDF5 could not ";
    Handle file_space(H5Screate_simple(static_cast<int>(full.size()), full.data(), nullptr), H5Sclose,
                      prefix + "create the shape of '" + name + "'.");
    auto create = [&] {
      Handle creation(ChecksummedDatasetCreation(file_type, full), H5Pclose, prefix + "lay out '" + name + "'.");
      return Handle(H5Dcreate2(parent, name.c_str(), file_type, file_space.get(), H5P_DEFAULT, creation.get(), H5P_DEFAULT),
                    H5Dclose, prefix + "create '" + name + "'.");
    };
    Handle set = first_ ? create()
                        : Handle(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, prefix + "reopen '" + name + "'.");
    if (first_) w_.Units(set.get());
    Dims count = full;
    count[0] = rows;
    if (Count(count) == 0) return;
    Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                     prefix + "create the shape of a batch of '" + name + "'.");
    if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0) {
      w_.Fail("select rows of '" + name + "'");
    }
    errno = 0;
    if (H5Dwrite(set.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, values) < 0) {
      w_.FailWrite("write '" + name + "'");
    }
  }

  const Writer& w_;
  bool first_;
  hsize_t total_, offset_;
  std::map<std::string, hsize_t>& flat_written_;
};

// Flat values plus (start, count) per item: the ragged layout of /flights/allan.
struct Ragged {
  std::vector<double> values;
  std::vector<long long> start, count;
  void Add(const std::vector<double>& v) {
    start.push_back(static_cast<long long>(values.size()));
    count.push_back(static_cast<long long>(v.size()));
    values.insert(values.end(), v.begin(), v.end());
  }
};

// The (start, count) index of a batch whose first item's values begin at `base` of the flat array.
void WriteRaggedIndex(const RowWriter& w, hid_t g, const Dims& dims, const Ragged& r, hsize_t base) {
  std::vector<long long> start = r.start;
  for (long long& s : start) s += static_cast<long long>(base);
  w.Int64s(g, "start", dims, start);
  w.Int64s(g, "count", dims, r.count);
}

std::vector<double> RowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> v;
  v.reserve(m.size());
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
  return v;
}

std::vector<double> EigPairs(const std::vector<std::complex<double>>& eig) {
  std::vector<double> v;
  for (const auto& z : eig) {
    v.push_back(z.real());
    v.push_back(z.imag());
  }
  return v;
}

bool HasModel(const doe::IdentResult& id) { return id.A.size() > 0; }

using Shape = CampaignFileLayout::Shape;
Shape ShapeOf(const Eigen::MatrixXd& m) { return {m.rows(), m.cols()}; }
void Widen(Shape& s, const Eigen::MatrixXd& m) {
  s.first = std::max<std::int64_t>(s.first, m.rows());
  s.second = std::max<std::int64_t>(s.second, m.cols());
}

// The shapes of A, B, C, K, innovation_cov and eig_A (count × 2) of one identification.
std::vector<Shape> ModelShapes(const doe::IdentResult& id) {
  return {ShapeOf(id.A), ShapeOf(id.B), ShapeOf(id.C), ShapeOf(id.K), ShapeOf(id.innovation_cov),
          Shape(static_cast<std::int64_t>(id.eig_A.size()), 2)};
}

// A layout's stacked model shapes as the writer uses them: none when the shapes differ, all zero
// (eig_A 0 × 2) when no flight has a model.
std::optional<std::vector<Shape>> StackedShapes(const CampaignFileLayout& layout) {
  if (layout.stack_differs) return std::nullopt;
  if (layout.stack) return layout.stack;
  std::vector<Shape> zero(6, Shape(0, 0));
  zero[5] = Shape(0, 2);
  return zero;
}

std::array<double, 6> StatValues(const estimation::ErrorStatistics& s) {
  return {s.rmse, s.mean, s.median, s.std, s.min, s.max};
}
constexpr std::array<const char*, 6> kStatNames = {"rmse", "mean", "median", "std", "min", "max"};

std::string FlightLabel(const doe::FlightResult& f) {
  return "flight (campaign " + std::to_string(f.campaign) + ", run " + std::to_string(f.run) + ")";
}

// name, notes, ate_*, rot_ape_deg_* and rot_ape_pairs, sim3_scale, interpolated_fraction (N)
// and the rpe group (N × L) of /flights.
void WriteTrajectoryErrors(const RowWriter& w, hid_t g, const std::vector<doe::FlightResult>& flights,
                           std::size_t lengths) {
  const hsize_t n = flights.size();
  std::vector<std::string> names, notes;
  std::vector<int> ate_pairs, rot_pairs;
  std::array<std::vector<double>, 6> ate, rot;
  std::vector<double> sim3_scale, interpolated;
  for (const doe::FlightResult& f : flights) {
    names.push_back(doe::FlightName(f));
    notes.push_back(f.notes);
    const bool have = f.trajectory.computed;
    ate_pairs.push_back(have ? static_cast<int>(f.trajectory.ate.count) : 0);
    const std::array<double, 6> v = StatValues(f.trajectory.ate);
    for (std::size_t k = 0; k < 6; ++k) ate[k].push_back(have ? v[k] : kNaN);
    const bool have_rot = have && f.trajectory.rotation_deg.count > 0;
    rot_pairs.push_back(have_rot ? static_cast<int>(f.trajectory.rotation_deg.count) : 0);
    const std::array<double, 6> r = StatValues(f.trajectory.rotation_deg);
    for (std::size_t k = 0; k < 6; ++k) rot[k].push_back(have_rot ? r[k] : kNaN);
    sim3_scale.push_back(have ? f.trajectory.sim3_scale : kNaN);
    interpolated.push_back(have ? f.trajectory.interpolated_fraction : kNaN);
  }
  w.Strings(g, "name", {n}, names);
  w.Strings(g, "notes", {n}, notes);
  w.Ints(g, "ate_pairs", {n}, ate_pairs);
  for (std::size_t k = 0; k < 6; ++k) w.Doubles(g, (std::string("ate_") + kStatNames[k]).c_str(), {n}, ate[k]);
  w.Ints(g, "rot_ape_pairs", {n}, rot_pairs);
  for (std::size_t k = 0; k < 6; ++k) w.Doubles(g, (std::string("rot_ape_deg_") + kStatNames[k]).c_str(), {n}, rot[k]);
  w.Doubles(g, "sim3_scale", {n}, sim3_scale);
  w.Doubles(g, "interpolated_fraction", {n}, interpolated);
  if (lengths == 0) return;
  Handle rpe = w.Group(g, "rpe");
  const hsize_t l = lengths;
  std::vector<double> length(n * l, kNaN);
  std::vector<int> pairs(n * l, 0);
  // trans, trans_perc, rot_deg × the six statistics
  std::array<std::array<std::vector<double>, 6>, 3> stats;
  for (auto& kind : stats)
    for (auto& v : kind) v.assign(n * l, kNaN);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const auto& rpe_i = flights[i].trajectory.rpe;
    if (rpe_i.size() > l) w.Refuse("the layout has fewer RPE lengths than " + FlightLabel(flights[i]) + ".");
    for (std::size_t j = 0; j < rpe_i.size(); ++j) {
      const estimation::RelativeError& e = rpe_i[j];
      const std::size_t at = i * l + j;
      length[at] = e.length;
      pairs[at] = static_cast<int>(e.translation.count);
      const estimation::ErrorStatistics* kinds[] = {&e.translation, &e.translation_percent, &e.rotation_deg};
      for (std::size_t k = 0; k < 3; ++k) {
        const std::array<double, 6> v = StatValues(*kinds[k]);
        for (std::size_t m = 0; m < 6; ++m) stats[k][m][at] = v[m];
      }
    }
  }
  w.Doubles(rpe.get(), "length", {n, l}, length);
  w.Ints(rpe.get(), "pairs", {n, l}, pairs);
  static const char* const kKinds[] = {"trans_", "trans_perc_", "rot_deg_"};
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t m = 0; m < 6; ++m) {
      w.Doubles(rpe.get(), (std::string(kKinds[k]) + kStatNames[m]).c_str(), {n, l}, stats[k][m]);
    }
  }
}

// Matrices of a batch of flights stacked N × rows × cols, each padded with NaN to the layout's
// shape (an absent matrix is all NaN).
void WriteMatrixStack(const RowWriter& w, hid_t g, const std::string& name, const std::vector<const Eigen::MatrixXd*>& ms,
                      Shape shape) {
  const auto rows = static_cast<hsize_t>(shape.first), cols = static_cast<hsize_t>(shape.second);
  std::vector<double> values(ms.size() * rows * cols, kNaN);
  for (std::size_t i = 0; i < ms.size(); ++i) {
    if (static_cast<hsize_t>(ms[i]->rows()) > rows || static_cast<hsize_t>(ms[i]->cols()) > cols) {
      w.Refuse("a " + std::to_string(ms[i]->rows()) + " x " + std::to_string(ms[i]->cols()) + " " + name +
                              " is larger than the layout of the file (" + DimsText({rows, cols}) + ").");
    }
    for (Eigen::Index r = 0; r < ms[i]->rows(); ++r)
      for (Eigen::Index c = 0; c < ms[i]->cols(); ++c) values[(i * rows + r) * cols + c] = (*ms[i])(r, c);
  }
  w.Doubles(g, name, {ms.size(), rows, cols}, values);
}
void WriteVectorStack(const RowWriter& w, hid_t g, const std::string& name, const std::vector<const std::vector<double>*>& vs,
                      std::int64_t length) {
  const auto cols = static_cast<hsize_t>(length);
  std::vector<double> values(vs.size() * cols, kNaN);
  for (std::size_t i = 0; i < vs.size(); ++i) {
    if (vs[i]->size() > cols) {
      w.Refuse("a " + name + " of " + std::to_string(vs[i]->size()) +
                              " values is longer than the layout of the file (" + std::to_string(cols) + ").");
    }
    std::copy(vs[i]->begin(), vs[i]->end(), values.begin() + i * cols);
  }
  w.Doubles(g, name, {vs.size(), cols}, values);
}

// The noise model's checks of the identifications of a batch (doe::IdentResult): Σe against the
// residual power, the Ljung–Box and past-input p-values per output, and the consistency flag.
struct NoiseChecks {
  std::vector<double> ratio, ljung_box, input_correlation;
  std::vector<signed char> consistent;
  void Add(const doe::IdentResult& id) {
    ratio.insert(ratio.end(), id.innovation_cov_ratio.begin(), id.innovation_cov_ratio.end());
    ljung_box.insert(ljung_box.end(), id.ljung_box_p.begin(), id.ljung_box_p.end());
    input_correlation.insert(input_correlation.end(), id.input_correlation_p.begin(), id.input_correlation_p.end());
    consistent.push_back(id.noise_consistent ? 1 : 0);
  }
  void Write(const RowWriter& w, hid_t g, hsize_t n) const {
    w.Doubles(g, "innovation_cov_ratio", {n, doe::kAxes}, ratio);
    w.Doubles(g, "ljung_box_p", {n, doe::kAxes}, ljung_box);
    w.Doubles(g, "input_correlation_p", {n, doe::kAxes}, input_correlation);
    w.Flags(g, "noise_consistent", {n}, consistent);
  }
};

// /flights/state_space_truth, written when some flight has a state-space component.
void WriteStateSpaceTruth(const RowWriter& w, hid_t flights_group, const std::vector<doe::FlightResult>& flights,
                          const std::vector<Shape>& shapes) {
  Handle g = w.Group(flights_group, "state_space_truth");
  const hsize_t n = flights.size();
  std::vector<signed char> present, alone;
  std::vector<double> tav;
  std::vector<std::string> input;
  std::array<std::vector<const Eigen::MatrixXd*>, 7> ms;
  for (const doe::FlightResult& f : flights) {
    const doe::StateSpaceTruth& t = f.state_space_truth;
    present.push_back(t.present ? 1 : 0);
    alone.push_back(t.alone ? 1 : 0);
    tav.push_back(t.present ? t.tav : kNaN);
    input.push_back(t.generator_input);
    ms[0].push_back(&t.A);
    ms[1].push_back(&t.B);
    ms[2].push_back(&t.C);
    ms[3].push_back(&t.K);
    ms[4].push_back(&t.innovation_cov);
    ms[5].push_back(&t.K_min_phase);
    ms[6].push_back(&t.innovation_cov_min_phase);
  }
  w.Flags(g.get(), "present", {n}, present);
  w.Flags(g.get(), "alone", {n}, alone);
  w.Doubles(g.get(), "tav", {n}, tav);
  w.Strings(g.get(), "generator_input", {n}, input);
  static const char* const kNames[] = {"A", "B", "C", "K", "innovation_cov"};
  for (int i = 0; i < 5; ++i) WriteMatrixStack(w, g.get(), kNames[i], ms[i], shapes[i]);
  // The minimum-phase form of the same noise (the truth the noise channel is scored against).
  WriteMatrixStack(w, g.get(), "K_min_phase", ms[5], shapes[3]);
  WriteMatrixStack(w, g.get(), "innovation_cov_min_phase", ms[6], shapes[4]);
}

// /flights/ident_variants/METHOD.INPUT: every identification of analysis.ident.methods × inputs
// and its comparison with the truth; matrices NaN-padded to the largest order.
void WriteIdentVariants(const RowWriter& w, hid_t flights_group, const std::vector<doe::FlightResult>& flights,
                        const std::vector<CampaignFileLayout::Variant>& variants) {
  Handle group = w.Group(flights_group, "ident_variants");
  std::string order_text;
  for (const CampaignFileLayout::Variant& v : variants) order_text += (order_text.empty() ? "" : ",") + v.method + "." + v.input;
  w.AttrString(group.get(), "variants", order_text);
  const hsize_t n = flights.size();
  for (std::size_t k = 0; k < variants.size(); ++k) {
    Handle g = w.Group(group.get(), variants[k].method + "." + variants[k].input);
    w.AttrString(g.get(), "method", variants[k].method);
    w.AttrString(g.get(), "input", variants[k].input);
    w.AttrInt(g.get(), "index", static_cast<long long>(k));
    std::vector<signed char> ok, known, has;
    std::vector<std::string> error;
    std::vector<int> order;
    std::vector<double> dsigma, emax, h2, h2n, h2n_g, freq, dsigma_t, emax_t, sigma_g, sigma_g_t, pmean, pstd;
    NoiseChecks checks;
    std::array<std::vector<const Eigen::MatrixXd*>, 5> ms;
    std::vector<const std::vector<double>*> eig, eig_t;
    for (const doe::FlightResult& f : flights) {
      if (f.ident_variants.size() != variants.size() || f.ident_variants[k].method != variants[k].method ||
          f.ident_variants[k].input != variants[k].input) {
        w.Refuse("the identification variants of " + FlightLabel(f) + " are not those of the layout.");
      }
      const doe::IdentVariant& v = f.ident_variants[k];
      ok.push_back(v.ident.ok ? 1 : 0);
      has.push_back(HasModel(v.ident) ? 1 : 0);
      known.push_back(v.truth_known ? 1 : 0);
      error.push_back(v.ident.error);
      order.push_back(v.ident.order);
      dsigma.push_back(v.ident.dsigma_B);
      emax.push_back(v.ident.e_max);
      h2.push_back(v.rel_h2_error);
      h2n.push_back(v.rel_h2_noise_error);
      h2n_g.push_back(v.rel_h2_noise_error_generator);
      freq.push_back(v.rel_freq_error);
      checks.Add(v.ident);
      dsigma_t.push_back(v.dsigma_B_true);
      emax_t.push_back(v.e_max_true);
      for (int a = 0; a < doe::kAxes; ++a) {
        sigma_g.push_back(v.ident.sigma_G_max[a]);
        sigma_g_t.push_back(v.sigma_G_max_true[a]);
        pmean.push_back(v.ident.predictor_abs_mean[a]);
        pstd.push_back(v.ident.predictor_abs_std[a]);
      }
      ms[0].push_back(&v.ident.A);
      ms[1].push_back(&v.ident.B);
      ms[2].push_back(&v.ident.C);
      ms[3].push_back(&v.ident.K);
      ms[4].push_back(&v.ident.innovation_cov);
      eig.push_back(&v.eig_abs);
      eig_t.push_back(&v.eig_abs_true);
    }
    w.Flags(g.get(), "ok", {n}, ok);
    w.Flags(g.get(), "has_model", {n}, has);
    w.Strings(g.get(), "error", {n}, error);
    w.Ints(g.get(), "order", {n}, order);
    w.Flags(g.get(), "truth_known", {n}, known);
    w.Doubles(g.get(), "dsigma_B", {n}, dsigma);
    w.Doubles(g.get(), "e_max", {n}, emax);
    w.Doubles(g.get(), "sigma_G_max", {n, doe::kAxes}, sigma_g);
    w.Doubles(g.get(), "predictor_abs_mean", {n, doe::kAxes}, pmean);
    w.Doubles(g.get(), "predictor_abs_std", {n, doe::kAxes}, pstd);
    w.Doubles(g.get(), "rel_h2_error", {n}, h2);
    w.Doubles(g.get(), "rel_h2_noise_error", {n}, h2n);
    w.Doubles(g.get(), "rel_h2_noise_error_generator", {n}, h2n_g);
    w.Doubles(g.get(), "rel_freq_error", {n}, freq);
    checks.Write(w, g.get(), n);
    w.Doubles(g.get(), "dsigma_B_true", {n}, dsigma_t);
    w.Doubles(g.get(), "e_max_true", {n}, emax_t);
    w.Doubles(g.get(), "sigma_G_max_true", {n, doe::kAxes}, sigma_g_t);
    static const char* const kNames[] = {"A", "B", "C", "K", "innovation_cov"};
    for (int i = 0; i < 5; ++i) WriteMatrixStack(w, g.get(), kNames[i], ms[i], variants[k].matrices[i]);
    WriteVectorStack(w, g.get(), "eig_abs", eig, variants[k].eig_abs);
    WriteVectorStack(w, g.get(), "eig_abs_true", eig_t, variants[k].eig_abs_true);
  }
}

// One batch of /flights: rows [w.offset(), w.offset() + flights.size()).
void WriteFlights(const RowWriter& w, hid_t file, const std::vector<doe::FlightResult>& flights,
                  const CampaignFileLayout& layout) {
  Handle g = w.Group(file, "flights");
  const hsize_t n = flights.size();
  std::vector<int> campaign, run, point, replicate, samples;
  std::vector<std::string> status;
  std::vector<double> duration, rms;
  for (const doe::FlightResult& f : flights) {
    campaign.push_back(f.campaign);
    run.push_back(f.run);
    point.push_back(f.design_point);
    replicate.push_back(f.replicate);
    samples.push_back(f.vo_samples);
    status.push_back(f.status);
    duration.push_back(f.duration);
    rms.push_back(f.tracking_rms);
  }
  w.Ints(g.get(), "campaign", {n}, campaign);
  w.Ints(g.get(), "run", {n}, run);
  w.Ints(g.get(), "design_point", {n}, point);
  w.Ints(g.get(), "replicate", {n}, replicate);
  w.Ints(g.get(), "vo_samples", {n}, samples);
  w.Strings(g.get(), "status", {n}, status);
  w.Doubles(g.get(), "duration", {n}, duration);
  w.Doubles(g.get(), "tracking_rms", {n}, rms);
  WriteTrajectoryErrors(w, g.get(), flights, layout.rpe_lengths);

  {
    Handle noise = w.Group(g.get(), "noise");
    w.AttrString(noise.get(), "axes", "x,y,z");
    w.AttrString(noise.get(), "terms", "N,K,T_B,Q_B,R");
    std::vector<double> fit, truth, se, chi2;
    std::vector<signed char> known;
    std::vector<std::string> model;
    std::vector<int> bound, dof;
    std::vector<double> raw_chi2, threshold, aicc;
    std::vector<signed char> misfit, correlated;
    for (const doe::FlightResult& f : flights) {
      for (const doe::AxisNoiseResult& a : f.noise) {
        for (double v : TermValues(a.fit)) fit.push_back(v);
        for (double v : TermValues(a.truth)) truth.push_back(v);
        for (double v : TermValues(a.se)) se.push_back(v);
        known.push_back(a.truth_known ? 1 : 0);
        chi2.push_back(a.reduced_chi2);
        model.push_back(estimation::NoiseModelName(a.model));
        bound.push_back(a.at_bound);
        dof.push_back(a.dof);
        raw_chi2.push_back(a.chi2);
        threshold.push_back(a.misfit_threshold);
        misfit.push_back(a.misfit ? 1 : 0);
        correlated.push_back(a.se_correlated ? 1 : 0);
        for (double v : a.aicc) aicc.push_back(v);
      }
    }
    w.Doubles(noise.get(), "fit", {n, doe::kAxes, kTerms}, fit);
    w.Doubles(noise.get(), "truth", {n, doe::kAxes, kTerms}, truth);
    w.Doubles(noise.get(), "se", {n, doe::kAxes, kTerms}, se);
    w.Flags(noise.get(), "truth_known", {n, doe::kAxes}, known);
    w.Doubles(noise.get(), "reduced_chi2", {n, doe::kAxes}, chi2);
    w.Strings(noise.get(), "model", {n, doe::kAxes}, model);
    w.Ints(noise.get(), "at_bound", {n, doe::kAxes}, bound);
    w.Doubles(noise.get(), "chi2", {n, doe::kAxes}, raw_chi2);
    w.Ints(noise.get(), "dof", {n, doe::kAxes}, dof);
    w.Doubles(noise.get(), "misfit_threshold", {n, doe::kAxes}, threshold);
    w.Flags(noise.get(), "misfit", {n, doe::kAxes}, misfit);
    w.Flags(noise.get(), "se_correlated", {n, doe::kAxes}, correlated);
    w.Doubles(noise.get(), "aicc", {n, doe::kAxes, 3}, aicc);
  }
  {
    Handle allan = w.Group(g.get(), "allan");
    Ragged tau, adev, low, high;
    for (const doe::FlightResult& f : flights) {
      for (const doe::AxisNoiseResult& a : f.noise) {
        tau.Add(a.tau);
        adev.Add(a.adev);
        low.Add(a.ci_low);
        high.Add(a.ci_high);
      }
    }
    const hsize_t total = layout.allan_values;
    const hsize_t base = w.Flat(allan.get(), "tau", "allan/tau", total, tau.values);
    w.Flat(allan.get(), "adev", "allan/adev", total, adev.values);
    w.Flat(allan.get(), "ci_low", "allan/ci_low", total, low.values);
    w.Flat(allan.get(), "ci_high", "allan/ci_high", total, high.values);
    WriteRaggedIndex(w, allan.get(), {n, doe::kAxes}, tau, base);
  }
  {
    Handle ident = w.Group(g.get(), "ident");
    std::vector<signed char> ok;
    std::vector<std::string> error;
    std::vector<int> order;
    std::vector<double> dsigma, emax, sigma_g, pmean, pstd;
    NoiseChecks checks;
    Ragged sv;
    for (const doe::FlightResult& f : flights) {
      const doe::IdentResult& id = f.ident;
      checks.Add(id);
      ok.push_back(id.ok ? 1 : 0);
      error.push_back(id.error);
      order.push_back(id.order);
      dsigma.push_back(id.dsigma_B);
      emax.push_back(id.e_max);
      for (int a = 0; a < doe::kAxes; ++a) {
        sigma_g.push_back(id.sigma_G_max[a]);
        pmean.push_back(id.predictor_abs_mean[a]);
        pstd.push_back(id.predictor_abs_std[a]);
      }
      sv.Add(std::vector<double>(id.singular_values.data(), id.singular_values.data() + id.singular_values.size()));
    }
    w.Flags(ident.get(), "ok", {n}, ok);
    w.Strings(ident.get(), "error", {n}, error);
    w.Ints(ident.get(), "order", {n}, order);
    w.Doubles(ident.get(), "dsigma_B", {n}, dsigma);
    w.Doubles(ident.get(), "e_max", {n}, emax);
    w.Doubles(ident.get(), "sigma_G_max", {n, doe::kAxes}, sigma_g);
    w.Doubles(ident.get(), "predictor_abs_mean", {n, doe::kAxes}, pmean);
    w.Doubles(ident.get(), "predictor_abs_std", {n, doe::kAxes}, pstd);
    checks.Write(w, ident.get(), n);
    {
      Handle s = w.Group(ident.get(), "singular_values");
      const hsize_t base = w.Flat(s.get(), "values", "ident/singular_values", layout.singular_values, sv.values);
      WriteRaggedIndex(w, s.get(), {n}, sv, base);
    }
    static const char* const kMatrices[] = {"A", "B", "C", "K", "innovation_cov"};
    auto matrix = [](const doe::IdentResult& id, int i) -> const Eigen::MatrixXd& {
      switch (i) {
        case 0: return id.A;
        case 1: return id.B;
        case 2: return id.C;
        case 3: return id.K;
        default: return id.innovation_cov;
      }
    };
    if (const std::optional<std::vector<Shape>> stacked = StackedShapes(layout)) {
      const std::vector<Shape>& shapes = *stacked;
      w.AttrString(ident.get(), "layout", "stacked");
      std::vector<signed char> has;
      for (const doe::FlightResult& f : flights) has.push_back(HasModel(f.ident) ? 1 : 0);
      w.Flags(ident.get(), "has_model", {n}, has);
      for (int i = 0; i < 6; ++i) {
        const auto [rows, cols] = shapes[i];
        std::vector<double> all;
        all.reserve(n * rows * cols);
        for (const doe::FlightResult& f : flights) {
          if (!HasModel(f.ident)) {
            all.insert(all.end(), static_cast<std::size_t>(rows * cols), kNaN);
          } else if (ModelShapes(f.ident) != shapes) {
            w.Refuse("the model of " + FlightLabel(f) + " does not have the shapes of the layout.");
          } else {
            const std::vector<double> v = i < 5 ? RowMajor(matrix(f.ident, i)) : EigPairs(f.ident.eig_A);
            all.insert(all.end(), v.begin(), v.end());
          }
        }
        w.Doubles(ident.get(), i < 5 ? kMatrices[i] : "eig_A", {n, hsize_t(rows), hsize_t(cols)}, all);
      }
    } else {
      w.AttrString(ident.get(), "layout", "per_flight");
      Handle models = w.Group(ident.get(), "models");
      for (std::size_t k = 0; k < flights.size(); ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "%06llu", static_cast<unsigned long long>(w.offset() + k));
        Handle m = w.plain().Group(models.get(), name);
        const doe::IdentResult& id = flights[k].ident;
        for (int i = 0; i < 5; ++i) {
          const Eigen::MatrixXd& x = matrix(id, i);
          w.plain().Doubles(m.get(), kMatrices[i], {hsize_t(x.rows()), hsize_t(x.cols())}, RowMajor(x));
        }
        w.plain().Doubles(m.get(), "eig_A", {id.eig_A.size(), 2}, EigPairs(id.eig_A));
      }
    }
  }
  if (layout.state_space) WriteStateSpaceTruth(w, g.get(), flights, layout.state_space_matrices);
  if (!layout.variants_differ && !layout.variants.empty()) WriteIdentVariants(w, g.get(), flights, layout.variants);
}

// The layout of one ANOVA group as its data has it: the first campaign's responses, the longest
// list of sources of any response.
AnovaGroupLayout AnovaLayoutOf(const std::vector<doe::CampaignAnova>& anova) {
  AnovaGroupLayout layout;
  layout.campaigns = anova.size();
  if (!anova.empty()) {
    for (const doe::ResponseAnova& r : anova.front().responses) layout.responses.push_back(r.response);
  }
  for (const doe::CampaignAnova& c : anova) {
    for (const doe::ResponseAnova& r : c.responses) {
      if (r.sources.size() > layout.sources.size()) {
        layout.sources.clear();
        for (const estimation::AnovaRow& row : r.sources) layout.sources.push_back(row.name);
      }
    }
  }
  return layout;
}

// Rows [w.offset(), w.offset() + anova.size()) of the ANOVA group `g` laid out as `layout`.
void WriteAnovaRows(const RowWriter& w, hid_t g, const std::vector<doe::CampaignAnova>& anova,
                    const AnovaGroupLayout& layout) {
  const std::vector<std::string>& responses = layout.responses;
  const std::vector<std::string>& sources = layout.sources;
  const hsize_t nc = anova.size(), nj = responses.size(), ns = sources.size();
  if (w.first()) {
    w.plain().Strings(g, "response_names", {nj}, responses);
    w.plain().Strings(g, "source_names", {ns}, sources);
  }
  std::vector<int> campaign, source_count;
  std::vector<signed char> ok;
  std::vector<std::string> error, residual_name;
  std::vector<double> ss(nc * nj * ns, kNaN), df = ss, ms = ss, f = ss, p = ss;
  std::vector<double> rss, rdf, rms, rf, rp, tss, tdf, lambda;
  for (std::size_t c = 0; c < anova.size(); ++c) {
    campaign.push_back(anova[c].campaign);
    if (anova[c].responses.size() != nj) {
      w.Refuse("the ANOVA of campaign " + std::to_string(anova[c].campaign) + " has " +
               std::to_string(anova[c].responses.size()) + " responses, the first campaign " + std::to_string(nj) +
               "; every campaign must analyse the same responses.");
    }
    for (std::size_t j = 0; j < nj; ++j) {
      const doe::ResponseAnova& r = anova[c].responses[j];
      if (r.response != responses[j]) {
        w.Refuse("response " + std::to_string(j + 1) + " of the ANOVA of campaign " +
                 std::to_string(anova[c].campaign) + " is '" + r.response + "', of the first campaign '" +
                 responses[j] + "'; every campaign must analyse the same responses in the same order.");
      }
      ok.push_back(r.ok ? 1 : 0);
      error.push_back(r.error);
      source_count.push_back(static_cast<int>(r.sources.size()));
      for (std::size_t k = 0; k < r.sources.size(); ++k) {
        const estimation::AnovaRow& row = r.sources[k];
        if (k >= ns || row.name != sources[k]) {
          w.Refuse("source " + std::to_string(k + 1) + " of the ANOVA of '" + r.response + "' in campaign " +
                   std::to_string(anova[c].campaign) + " is '" + row.name + "', elsewhere '" +
                   (k < ns ? sources[k] : std::string("none")) + "'; every ANOVA must have the same model terms.");
        }
        const std::size_t at = (c * nj + j) * ns + k;
        ss[at] = row.ss;
        df[at] = row.df;
        ms[at] = row.ms;
        f[at] = row.f;
        p[at] = row.p;
      }
      residual_name.push_back(r.residual.name);
      rss.push_back(r.residual.ss);
      rdf.push_back(r.residual.df);
      rms.push_back(r.residual.ms);
      rf.push_back(r.residual.f);
      rp.push_back(r.residual.p);
      tss.push_back(r.total.ss);
      tdf.push_back(r.total.df);
      lambda.push_back(r.lambda);
    }
  }
  w.Ints(g, "campaign", {nc}, campaign);
  w.Flags(g, "ok", {nc, nj}, ok);
  w.Strings(g, "error", {nc, nj}, error);
  w.Ints(g, "source_count", {nc, nj}, source_count);
  w.Doubles(g, "ss", {nc, nj, ns}, ss);
  w.Doubles(g, "df", {nc, nj, ns}, df);
  w.Doubles(g, "ms", {nc, nj, ns}, ms);
  w.Doubles(g, "f", {nc, nj, ns}, f);
  w.Doubles(g, "p", {nc, nj, ns}, p);
  w.Strings(g, "residual_name", {nc, nj}, residual_name);
  w.Doubles(g, "residual_ss", {nc, nj}, rss);
  w.Doubles(g, "residual_df", {nc, nj}, rdf);
  w.Doubles(g, "residual_ms", {nc, nj}, rms);
  w.Doubles(g, "residual_f", {nc, nj}, rf);
  w.Doubles(g, "residual_p", {nc, nj}, rp);
  w.Doubles(g, "total_ss", {nc, nj}, tss);
  w.Doubles(g, "total_df", {nc, nj}, tdf);
  w.Doubles(g, "lambda", {nc, nj}, lambda);
}

void WriteRootAttributes(const Writer& w, hid_t root, const doe::CampaignResults& r, std::size_t flights) {
  w.AttrString(root, "format", kFormat);
  w.AttrInt(root, "version", kVersion);
  w.AttrString(root, "scenario_name", r.scenario_name);
  w.AttrString(root, "scenario_text", r.scenario_text);
  w.AttrUInt64(root, "seed", r.seed);
  w.AttrInt(root, "campaigns", r.campaigns);
  w.AttrString(root, "noise_model", estimation::NoiseModelName(r.noise_model));
  w.AttrString(root, "anova_model", r.anova_model);
  w.AttrInt(root, "shard_index", r.shard_index);
  w.AttrInt(root, "shard_count", r.shard_count);
  w.AttrString(root, "vodoe_version", r.vodoe_version);
  w.AttrString(root, "flight_reuse", r.flight_reuse);
  w.AttrInt(root, "flight_reuse_block", r.flight_reuse_block);
  w.AttrInt(root, "flights", static_cast<long long>(flights));
}

// ---- reading ---------------------------------------------------------------------------------

class Reader {
 public:
  Reader(std::string path, hid_t file) : path_(std::move(path)), file_(file) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw CampaignFileError("The campaign file '" + path_ + "' " + what);
  }

  bool Exists(const std::string& name) const {
    // H5Lexists checks one link at a time: walk the path so a missing parent is not an error.
    std::string prefix;
    std::stringstream parts(name);
    for (std::string part; std::getline(parts, part, '/');) {
      if (part.empty()) continue;
      prefix += "/" + part;
      if (H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }

  Handle Open(const std::string& name) const {
    if (!Exists(name)) {
      Fail("has no dataset '" + name + "'; it was not written by `vodoe run` of this version, or is damaged.");
    }
    return Handle(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose,
                  "The campaign file '" + path_ + "' has an unreadable dataset '" + name + "' (truncated or damaged?).");
  }

  Dims Shape(hid_t set, const std::string& name) const {
    Handle space(H5Dget_space(set), H5Sclose, "The campaign file '" + path_ + "' has a damaged dataset '" + name + "'.");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) Fail("has a damaged dataset '" + name + "'.");
    Dims dims(rank);
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return dims;
  }

  // Reads `name`, which must have the shape `want` (empty = any shape, returned in `got`).
  void Read(const std::string& name, hid_t mem_type, const Dims& want, void* out, std::size_t out_count,
            Dims* got = nullptr) const {
    Handle set = Open(name);
    const Dims dims = Shape(set.get(), name);
    if (got) {
      *got = dims;
    } else if (dims != want) {
      Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected " + DimsText(want) + "; the file is inconsistent.");
    }
    if (Count(dims) != out_count) Fail("has '" + name + "' of shape " + DimsText(dims) + ", which does not fit.");
    if (out_count > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
      if (Hdf5ChecksumFailed()) Fail(ChecksumFailureText(name));
      Fail("cannot be read at '" + name + "' (truncated or damaged?).");
    }
  }

  Dims ShapeOf(const std::string& name) const {
    Handle set = Open(name);
    return Shape(set.get(), name);
  }

  // Checks the shape before anything is allocated for it: a damaged count must not become a
  // huge allocation.
  void Expect(const std::string& name, const Dims& want) const {
    const Dims dims = ShapeOf(name);
    if (dims != want) {
      Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected " + DimsText(want) + "; the file is inconsistent.");
    }
  }

  std::vector<double> Doubles(const std::string& name, const Dims& want) const {
    Expect(name, want);
    std::vector<double> v(Count(want));
    Read(name, H5T_NATIVE_DOUBLE, want, v.data(), v.size());
    return v;
  }
  // Any 1-D length: for the flat values of ragged data.
  std::vector<double> Flat(const std::string& name) const {
    const Dims dims = ShapeOf(name);
    if (dims.size() != 1) Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected one dimension.");
    return Doubles(name, dims);
  }
  std::vector<int> Ints(const std::string& name, const Dims& want) const {
    Expect(name, want);
    std::vector<int> v(Count(want));
    Read(name, H5T_NATIVE_INT, want, v.data(), v.size());
    return v;
  }
  std::vector<long long> Longs(const std::string& name, const Dims& want) const {
    Expect(name, want);
    std::vector<long long> v(Count(want));
    Read(name, H5T_NATIVE_LLONG, want, v.data(), v.size());
    return v;
  }
  std::vector<signed char> Flags(const std::string& name, const Dims& want) const {
    Expect(name, want);
    std::vector<signed char> v(Count(want));
    Read(name, H5T_NATIVE_SCHAR, want, v.data(), v.size());
    return v;
  }
  std::vector<std::string> Strings(const std::string& name, const Dims& want) const {
    Expect(name, want);
    Handle type = StringType(path_);
    std::vector<char*> ptrs(Count(want), nullptr);
    Read(name, type.get(), want, ptrs.data(), ptrs.size());
    std::vector<std::string> v;
    v.reserve(ptrs.size());
    for (char* p : ptrs) {
      v.emplace_back(p ? p : "");
      H5free_memory(p);
    }
    return v;
  }
  // A 1-D list of strings of any length.
  std::vector<std::string> StringList(const std::string& name) const {
    const Dims dims = ShapeOf(name);
    if (dims.size() != 1) Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected one dimension.");
    return Strings(name, dims);
  }

  Handle OpenAttr(const std::string& object, const char* name) const {
    if (!Exists(object) || H5Aexists_by_name(file_, object.c_str(), name, H5P_DEFAULT) <= 0) {
      Fail("has no attribute '" + std::string(name) + "' on '" + object + "'; it was not written by `vodoe run`.");
    }
    return Handle(H5Aopen_by_name(file_, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  "The campaign file '" + path_ + "' has an unreadable attribute '" + name + "' on '" + object + "'.");
  }
  long long AttrInt(const std::string& object, const char* name) const {
    Handle a = OpenAttr(object, name);
    long long v = 0;
    if (H5Aread(a.get(), H5T_NATIVE_LLONG, &v) < 0) Fail("has an unreadable attribute '" + std::string(name) + "'.");
    return v;
  }
  unsigned long long AttrUInt64(const std::string& object, const char* name) const {
    Handle a = OpenAttr(object, name);
    unsigned long long v = 0;
    if (H5Aread(a.get(), H5T_NATIVE_ULLONG, &v) < 0) Fail("has an unreadable attribute '" + std::string(name) + "'.");
    return v;
  }
  std::string AttrString(const std::string& object, const char* name) const {
    Handle a = OpenAttr(object, name);
    Handle file_type(H5Aget_type(a.get()), H5Tclose, "The campaign file '" + path_ + "' has a damaged attribute.");
    if (H5Tget_class(file_type.get()) != H5T_STRING) {
      Fail("has the attribute '" + std::string(name) + "' on '" + object + "' that is not a string.");
    }
    Handle type = StringType(path_);
    char* value = nullptr;
    if (H5Aread(a.get(), type.get(), &value) < 0) Fail("has an unreadable attribute '" + std::string(name) + "'.");
    std::string s = value ? value : "";
    H5free_memory(value);
    return s;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  hid_t file_;
};

int ToInt(long long v, const Reader& r, const std::string& what) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    r.Fail("has " + what + " = " + std::to_string(v) + ", out of range.");
  }
  return static_cast<int>(v);
}

doe::Design ReadDesign(const Reader& r) {
  doe::Design d;
  d.design_points = ToInt(r.AttrInt("/design", "design_points"), r, "/design design_points");
  const std::vector<std::string> names = r.StringList("/design/factor_names");
  const hsize_t nf = names.size();
  const std::vector<std::string> units = r.Strings("/design/factor_units", {nf});
  const std::vector<std::string> kinds = r.Strings("/design/factor_kinds", {nf});
  for (std::size_t i = 0; i < nf; ++i) {
    doe::Factor f;
    f.name = names[i];
    f.unit = units[i];
    if (kinds[i] == "quantitative") {
      f.kind = doe::FactorKind::kQuantitative;
    } else if (kinds[i] == "qualitative") {
      f.kind = doe::FactorKind::kQualitative;
    } else {
      r.Fail("has the factor kind '" + kinds[i] + "' in /design/factor_kinds, not 'quantitative' or 'qualitative'.");
    }
    const std::string group = "/design/factors/" + f.name;
    f.labels = r.StringList(group + "/labels");
    f.values = r.Flat(group + "/values");
    d.factors.push_back(std::move(f));
  }
  d.block_words = r.StringList("/design/block_words");
  const Dims runs = r.ShapeOf("/design/run");
  if (runs.size() != 1) r.Fail("has '/design/run' of shape " + DimsText(runs) + ", expected one dimension.");
  const hsize_t nr = runs[0];
  const std::vector<int> run = r.Ints("/design/run", {nr}), std_order = r.Ints("/design/std_order", {nr}),
                         order = r.Ints("/design/order", {nr}), block = r.Ints("/design/block", {nr}),
                         point = r.Ints("/design/design_point", {nr}), replicate = r.Ints("/design/replicate", {nr}),
                         level_index = r.Ints("/design/level_index", {nr, nf});
  const std::vector<signed char> center = r.Flags("/design/center", {nr});
  const std::vector<double> level_value = r.Doubles("/design/level_value", {nr, nf});
  const std::vector<std::string> level_label = r.Strings("/design/level_label", {nr, nf});
  for (std::size_t i = 0; i < nr; ++i) {
    doe::DesignRun dr;
    dr.run = run[i];
    dr.std_order = std_order[i];
    dr.order = order[i];
    dr.block = block[i];
    dr.design_point = point[i];
    dr.replicate = replicate[i];
    dr.center = center[i] != 0;
    for (std::size_t j = 0; j < nf; ++j) {
      const std::size_t at = i * nf + j;
      dr.levels.push_back({.level_index = level_index[at], .value = level_value[at], .label = level_label[at]});
    }
    d.runs.push_back(std::move(dr));
  }
  if (r.Exists("/design/fraction")) {
    const int k = ToInt(r.AttrInt("/design/fraction", "k"), r, "/design/fraction k");
    const Dims p = r.ShapeOf("/design/fraction/generator_factor");
    if (p.size() != 1) r.Fail("has '/design/fraction/generator_factor' that is not one-dimensional.");
    const std::vector<int> factor = r.Ints("/design/fraction/generator_factor", p),
                           base = r.Ints("/design/fraction/generator_base", p),
                           sign = r.Ints("/design/fraction/generator_sign", p);
    std::vector<doe::Generator> generators;
    for (std::size_t i = 0; i < p[0]; ++i) {
      generators.push_back({.factor = factor[i], .base = static_cast<doe::Word>(base[i]), .sign = sign[i]});
    }
    try {
      d.fraction = doe::AnalyzeFraction(k, generators);
    } catch (const std::invalid_argument& e) {
      r.Fail(std::string("has generators in /design/fraction that do not define a fraction: ") + e.what());
    }
  }
  return d;
}

// Splits flat values by (start, count), checking that every slice lies inside.
std::vector<std::vector<double>> Unflatten(const Reader& r, const std::string& name, const std::vector<double>& values,
                                           const std::vector<long long>& start, const std::vector<long long>& count) {
  std::vector<std::vector<double>> out;
  out.reserve(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) {
    const auto size = static_cast<long long>(values.size());
    if (start[i] < 0 || count[i] < 0 || start[i] > size || count[i] > size - start[i]) {
      r.Fail("has a slice [" + std::to_string(start[i]) + ", +" + std::to_string(count[i]) + ") of '" + name +
             "' outside its " + std::to_string(values.size()) + " values; the file is inconsistent.");
    }
    out.emplace_back(values.begin() + start[i], values.begin() + start[i] + count[i]);
  }
  return out;
}

Eigen::MatrixXd MatrixFrom(const double* row_major, hsize_t rows, hsize_t cols) {
  Eigen::MatrixXd m(rows, cols);
  for (hsize_t i = 0; i < rows; ++i)
    for (hsize_t j = 0; j < cols; ++j) m(i, j) = row_major[i * cols + j];
  return m;
}

std::vector<std::complex<double>> EigFrom(const double* pairs, hsize_t n) {
  std::vector<std::complex<double>> v;
  for (hsize_t i = 0; i < n; ++i) v.emplace_back(pairs[2 * i], pairs[2 * i + 1]);
  return v;
}

// The names, notes and trajectory errors of /flights; files written before they existed have
// none (the flights keep empty names and no trajectory error).
void ReadTrajectoryErrors(const Reader& r, hsize_t n, std::vector<doe::FlightResult>& flights) {
  if (!r.Exists("/flights/name")) return;
  const std::vector<std::string> names = r.Strings("/flights/name", {n}), notes = r.Strings("/flights/notes", {n});
  const std::vector<int> ate_pairs = r.Ints("/flights/ate_pairs", {n});
  std::array<std::vector<double>, 6> ate;
  for (std::size_t k = 0; k < 6; ++k) ate[k] = r.Doubles(std::string("/flights/ate_") + kStatNames[k], {n});
  auto set = [](estimation::ErrorStatistics& s, const std::array<double, 6>& v, Eigen::Index count) {
    s.rmse = v[0];
    s.mean = v[1];
    s.median = v[2];
    s.std = v[3];
    s.min = v[4];
    s.max = v[5];
    s.count = count;
  };
  for (std::size_t i = 0; i < n; ++i) {
    doe::FlightResult& f = flights[i];
    f.name = names[i];
    f.notes = notes[i];
    f.trajectory.computed = ate_pairs[i] > 0;
    if (f.trajectory.computed) set(f.trajectory.ate, {ate[0][i], ate[1][i], ate[2][i], ate[3][i], ate[4][i], ate[5][i]}, ate_pairs[i]);
  }
  // Files written before the rotation APE, the Sim(3) scale and the interpolated fraction
  // existed have none of them (the flights keep count 0 / NaN / 0).
  if (r.Exists("/flights/rot_ape_pairs")) {
    const std::vector<int> rot_pairs = r.Ints("/flights/rot_ape_pairs", {n});
    std::array<std::vector<double>, 6> rot;
    for (std::size_t k = 0; k < 6; ++k) rot[k] = r.Doubles(std::string("/flights/rot_ape_deg_") + kStatNames[k], {n});
    const std::vector<double> scale = r.Doubles("/flights/sim3_scale", {n});
    const std::vector<double> interpolated = r.Doubles("/flights/interpolated_fraction", {n});
    for (std::size_t i = 0; i < n; ++i) {
      doe::TrajectoryErrorResult& t = flights[i].trajectory;
      t.rotation_deg = estimation::ComputeErrorStatistics(Eigen::VectorXd());
      if (rot_pairs[i] > 0) set(t.rotation_deg, {rot[0][i], rot[1][i], rot[2][i], rot[3][i], rot[4][i], rot[5][i]}, rot_pairs[i]);
      t.sim3_scale = scale[i];
      t.interpolated_fraction = t.computed ? interpolated[i] : 0.0;
    }
  }
  if (!r.Exists("/flights/rpe")) return;
  const Dims dims = r.ShapeOf("/flights/rpe/length");
  if (dims.size() != 2 || dims[0] != n) r.Fail("has '/flights/rpe/length' of shape " + DimsText(dims) + ", expected (flights, lengths).");
  const hsize_t l = dims[1];
  const std::vector<double> length = r.Doubles("/flights/rpe/length", {n, l});
  const std::vector<int> pairs = r.Ints("/flights/rpe/pairs", {n, l});
  static const char* const kKinds[] = {"trans_", "trans_perc_", "rot_deg_"};
  std::array<std::array<std::vector<double>, 6>, 3> stats;
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t m = 0; m < 6; ++m) stats[k][m] = r.Doubles(std::string("/flights/rpe/") + kKinds[k] + kStatNames[m], {n, l});
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < l; ++j) {
      const std::size_t at = i * l + j;
      if (std::isnan(length[at])) continue;
      estimation::RelativeError e;
      e.length = length[at];
      estimation::ErrorStatistics* kinds[] = {&e.translation, &e.translation_percent, &e.rotation_deg};
      for (std::size_t k = 0; k < 3; ++k) {
        set(*kinds[k], {stats[k][0][at], stats[k][1][at], stats[k][2][at], stats[k][3][at], stats[k][4][at], stats[k][5][at]},
            pairs[at]);
      }
      flights[i].trajectory.rpe.push_back(e);
    }
  }
}

// The top-left rows × cols block of flight i of a stack read back as (N, R, C) values.
Eigen::MatrixXd Unstack(const std::vector<double>& v, const Dims& dims, std::size_t i, Eigen::Index rows,
                        Eigen::Index cols) {
  Eigen::MatrixXd m(rows, cols);
  const std::size_t R = dims[1], C = dims[2];
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = v[(i * R + r) * C + c];
  return m;
}

// A stacked N × R × C dataset of doubles, its shape checked.
std::pair<std::vector<double>, Dims> ReadStack(const Reader& r, const std::string& name, hsize_t n) {
  const Dims dims = r.ShapeOf(name);
  if (dims.size() != 3 || dims[0] != n) {
    r.Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected " + std::to_string(n) + " x rows x cols.");
  }
  return {r.Doubles(name, dims), dims};
}

// The noise checks of the identifications under `group` (NoiseChecks); files of vodoe before them
// have none: NaN, and not marked inconsistent (never checked).
template <typename IdentOf>
void ReadNoiseChecks(const Reader& r, const std::string& group, hsize_t n, IdentOf ident_of) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!r.Exists(group + "innovation_cov_ratio")) {
    for (std::size_t i = 0; i < n; ++i) {
      doe::IdentResult& id = ident_of(i);
      id.innovation_cov_ratio.fill(kNaN);
      id.ljung_box_p.fill(kNaN);
      id.input_correlation_p.fill(kNaN);
      id.noise_consistent = true;
    }
    return;
  }
  const Dims axes = {n, doe::kAxes};
  const std::vector<double> ratio = r.Doubles(group + "innovation_cov_ratio", axes),
                            ljung_box = r.Doubles(group + "ljung_box_p", axes),
                            input_correlation = r.Doubles(group + "input_correlation_p", axes);
  const std::vector<signed char> consistent = r.Flags(group + "noise_consistent", {n});
  for (std::size_t i = 0; i < n; ++i) {
    doe::IdentResult& id = ident_of(i);
    for (int a = 0; a < doe::kAxes; ++a) {
      id.innovation_cov_ratio[a] = ratio[i * doe::kAxes + a];
      id.ljung_box_p[a] = ljung_box[i * doe::kAxes + a];
      id.input_correlation_p[a] = input_correlation[i * doe::kAxes + a];
    }
    id.noise_consistent = consistent[i] != 0;
  }
}

void ReadStateSpaceTruth(const Reader& r, hsize_t n, std::vector<doe::FlightResult>& flights) {
  const std::string g = "/flights/state_space_truth/";
  if (!r.Exists("/flights/state_space_truth")) return;
  const std::vector<signed char> present = r.Flags(g + "present", {n}), alone = r.Flags(g + "alone", {n});
  const std::vector<double> tav = r.Doubles(g + "tav", {n});
  const std::vector<std::string> input = r.Strings(g + "generator_input", {n});
  static const char* const kNames[] = {"A", "B", "C", "K", "innovation_cov", "K_min_phase", "innovation_cov_min_phase"};
  const bool min_phase = r.Exists(g + "K_min_phase");
  std::array<std::pair<std::vector<double>, Dims>, 7> stacks;
  for (int k = 0; k < (min_phase ? 7 : 5); ++k) stacks[k] = ReadStack(r, g + kNames[k], n);
  for (std::size_t i = 0; i < n; ++i) {
    doe::StateSpaceTruth& t = flights[i].state_space_truth;
    t.present = present[i] != 0;
    t.alone = alone[i] != 0;
    t.generator_input = input[i];
    if (!t.present) continue;
    t.tav = tav[i];
    std::array<Eigen::MatrixXd*, 7> out = {&t.A, &t.B, &t.C, &t.K, &t.innovation_cov, &t.K_min_phase,
                                           &t.innovation_cov_min_phase};
    for (int k = 0; k < (min_phase ? 7 : 5); ++k) {
      const Dims& d = stacks[k].second;
      *out[k] = Unstack(stacks[k].first, d, i, static_cast<Eigen::Index>(d[1]), static_cast<Eigen::Index>(d[2]));
    }
    if (!min_phase) doe::SetMinimumPhaseTruth(t);  // a file of vodoe before it was stored
  }
}

std::vector<double> FinitePrefix(const std::vector<double>& v, const Dims& dims, std::size_t i) {
  std::vector<double> out;
  for (std::size_t k = 0; k < dims[1]; ++k) {
    const double x = v[i * dims[1] + k];
    if (std::isnan(x)) break;
    out.push_back(x);
  }
  return out;
}

void ReadIdentVariants(const Reader& r, hsize_t n, std::vector<doe::FlightResult>& flights) {
  if (!r.Exists("/flights/ident_variants")) return;
  std::vector<std::string> names;
  {
    std::stringstream list(r.AttrString("/flights/ident_variants", "variants"));
    for (std::string part; std::getline(list, part, ',');) names.push_back(part);
  }
  for (doe::FlightResult& f : flights) f.ident_variants.resize(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string g = "/flights/ident_variants/" + names[k] + "/";
    const std::string method = r.AttrString("/flights/ident_variants/" + names[k], "method"),
                      input = r.AttrString("/flights/ident_variants/" + names[k], "input");
    const std::vector<signed char> ok = r.Flags(g + "ok", {n}), has = r.Flags(g + "has_model", {n}),
                                   known = r.Flags(g + "truth_known", {n});
    const std::vector<std::string> error = r.Strings(g + "error", {n});
    const std::vector<int> order = r.Ints(g + "order", {n});
    const Dims axes = {n, doe::kAxes};
    const std::vector<double> dsigma = r.Doubles(g + "dsigma_B", {n}), emax = r.Doubles(g + "e_max", {n}),
                              h2 = r.Doubles(g + "rel_h2_error", {n}), h2n = r.Doubles(g + "rel_h2_noise_error", {n}),
                              freq = r.Doubles(g + "rel_freq_error", {n}), dsigma_t = r.Doubles(g + "dsigma_B_true", {n}),
                              emax_t = r.Doubles(g + "e_max_true", {n}), sigma_g = r.Doubles(g + "sigma_G_max", axes),
                              sigma_g_t = r.Doubles(g + "sigma_G_max_true", axes),
                              pmean = r.Doubles(g + "predictor_abs_mean", axes),
                              pstd = r.Doubles(g + "predictor_abs_std", axes);
    const bool generator_noise = r.Exists(g + "rel_h2_noise_error_generator");
    const std::vector<double> h2n_g =
        generator_noise ? r.Doubles(g + "rel_h2_noise_error_generator", {n}) : std::vector<double>(n, kNaN);
    ReadNoiseChecks(r, g, n, [&](std::size_t i) -> doe::IdentResult& { return flights[i].ident_variants[k].ident; });
    static const char* const kNames[] = {"A", "B", "C", "K", "innovation_cov"};
    std::array<std::pair<std::vector<double>, Dims>, 5> stacks;
    for (int m = 0; m < 5; ++m) stacks[m] = ReadStack(r, g + kNames[m], n);
    const Dims eig_dims = r.ShapeOf(g + "eig_abs"), eig_t_dims = r.ShapeOf(g + "eig_abs_true");
    if (eig_dims.size() != 2 || eig_dims[0] != n || eig_t_dims.size() != 2 || eig_t_dims[0] != n) {
      r.Fail("has '" + g + "eig_abs' or 'eig_abs_true' not of shape " + std::to_string(n) + " x count.");
    }
    const std::vector<double> eig = r.Doubles(g + "eig_abs", eig_dims), eig_t = r.Doubles(g + "eig_abs_true", eig_t_dims);
    for (std::size_t i = 0; i < n; ++i) {
      doe::IdentVariant& v = flights[i].ident_variants[k];
      v.method = method;
      v.input = input;
      v.ident.ok = ok[i] != 0;
      v.ident.error = error[i];
      v.ident.order = order[i];
      v.ident.dsigma_B = dsigma[i];
      v.ident.e_max = emax[i];
      for (int a = 0; a < doe::kAxes; ++a) {
        v.ident.sigma_G_max[a] = sigma_g[i * doe::kAxes + a];
        v.sigma_G_max_true[a] = sigma_g_t[i * doe::kAxes + a];
        v.ident.predictor_abs_mean[a] = pmean[i * doe::kAxes + a];
        v.ident.predictor_abs_std[a] = pstd[i * doe::kAxes + a];
      }
      v.truth_known = known[i] != 0;
      v.rel_h2_error = h2[i];
      v.rel_h2_noise_error = h2n[i];
      v.rel_h2_noise_error_generator = h2n_g[i];
      v.rel_freq_error = freq[i];
      v.dsigma_B_true = dsigma_t[i];
      v.e_max_true = emax_t[i];
      v.eig_abs = FinitePrefix(eig, eig_dims, i);
      v.eig_abs_true = FinitePrefix(eig_t, eig_t_dims, i);
      if (has[i]) {
        const Eigen::Index nx = order[i], m = static_cast<Eigen::Index>(stacks[1].second[2]),
                           l = static_cast<Eigen::Index>(stacks[2].second[1]);
        if (nx < 0 || static_cast<hsize_t>(nx) > stacks[0].second[1]) r.Fail("has an order outside the stacked A in '" + g + "'.");
        v.ident.A = Unstack(stacks[0].first, stacks[0].second, i, nx, nx);
        v.ident.B = Unstack(stacks[1].first, stacks[1].second, i, nx, m);
        v.ident.C = Unstack(stacks[2].first, stacks[2].second, i, l, nx);
        v.ident.K = Unstack(stacks[3].first, stacks[3].second, i, nx, l);
        v.ident.innovation_cov = Unstack(stacks[4].first, stacks[4].second, i, l, l);
      }
    }
  }
}

std::vector<doe::FlightResult> ReadFlights(const Reader& r, hsize_t n) {
  const Dims axes = {n, doe::kAxes}, terms = {n, doe::kAxes, kTerms};
  const std::vector<int> campaign = r.Ints("/flights/campaign", {n}), run = r.Ints("/flights/run", {n}),
                         point = r.Ints("/flights/design_point", {n}), replicate = r.Ints("/flights/replicate", {n}),
                         samples = r.Ints("/flights/vo_samples", {n});
  const std::vector<std::string> status = r.Strings("/flights/status", {n});
  const std::vector<double> duration = r.Doubles("/flights/duration", {n}), rms = r.Doubles("/flights/tracking_rms", {n});
  const std::vector<double> fit = r.Doubles("/flights/noise/fit", terms), truth = r.Doubles("/flights/noise/truth", terms),
                            se = r.Doubles("/flights/noise/se", terms), chi2 = r.Doubles("/flights/noise/reduced_chi2", axes);
  const std::vector<signed char> known = r.Flags("/flights/noise/truth_known", axes);
  // The fit diagnostics of issue 13 (absent from files written before them: defaults kept).
  const bool diagnostics = r.Exists("/flights/noise/model");
  std::vector<std::string> model;
  std::vector<int> bound, dof;
  std::vector<double> raw_chi2, threshold, aicc;
  std::vector<signed char> misfit, correlated;
  if (diagnostics) {
    model = r.Strings("/flights/noise/model", axes);
    bound = r.Ints("/flights/noise/at_bound", axes);
    dof = r.Ints("/flights/noise/dof", axes);
    raw_chi2 = r.Doubles("/flights/noise/chi2", axes);
    threshold = r.Doubles("/flights/noise/misfit_threshold", axes);
    misfit = r.Flags("/flights/noise/misfit", axes);
    correlated = r.Flags("/flights/noise/se_correlated", axes);
    aicc = r.Doubles("/flights/noise/aicc", {n, doe::kAxes, 3});
  }
  const std::vector<long long> start = r.Longs("/flights/allan/start", axes), count = r.Longs("/flights/allan/count", axes);
  const auto tau = Unflatten(r, "/flights/allan/tau", r.Flat("/flights/allan/tau"), start, count);
  const auto adev = Unflatten(r, "/flights/allan/adev", r.Flat("/flights/allan/adev"), start, count);
  const auto low = Unflatten(r, "/flights/allan/ci_low", r.Flat("/flights/allan/ci_low"), start, count);
  const auto high = Unflatten(r, "/flights/allan/ci_high", r.Flat("/flights/allan/ci_high"), start, count);

  const std::string id = "/flights/ident/";
  const std::vector<signed char> ok = r.Flags(id + "ok", {n});
  const std::vector<std::string> error = r.Strings(id + "error", {n});
  const std::vector<int> order = r.Ints(id + "order", {n});
  const std::vector<double> dsigma = r.Doubles(id + "dsigma_B", {n}), emax = r.Doubles(id + "e_max", {n}),
                            sigma_g = r.Doubles(id + "sigma_G_max", axes), pmean = r.Doubles(id + "predictor_abs_mean", axes),
                            pstd = r.Doubles(id + "predictor_abs_std", axes);
  const auto sv = Unflatten(r, id + "singular_values/values", r.Flat(id + "singular_values/values"),
                            r.Longs(id + "singular_values/start", {n}), r.Longs(id + "singular_values/count", {n}));

  std::vector<doe::FlightResult> flights(n);
  ReadTrajectoryErrors(r, n, flights);
  for (std::size_t i = 0; i < n; ++i) {
    doe::FlightResult& f = flights[i];
    f.campaign = campaign[i];
    f.run = run[i];
    f.design_point = point[i];
    f.replicate = replicate[i];
    f.vo_samples = samples[i];
    f.status = status[i];
    f.duration = duration[i];
    f.tracking_rms = rms[i];
    for (int a = 0; a < doe::kAxes; ++a) {
      const std::size_t ax = i * doe::kAxes + a, t = ax * kTerms;
      doe::AxisNoiseResult& x = f.noise[a];
      x.fit = {.n = fit[t], .k = fit[t + 1], .t_b = fit[t + 2], .q_b = fit[t + 3], .r = fit[t + 4]};
      x.truth = {.n = truth[t], .k = truth[t + 1], .t_b = truth[t + 2], .q_b = truth[t + 3], .r = truth[t + 4]};
      x.se.n = se[t];
      x.se.k = se[t + 1];
      x.se.t_b = se[t + 2];
      x.se.q_b = se[t + 3];
      x.se.r = se[t + 4];
      x.truth_known = known[ax] != 0;
      x.reduced_chi2 = chi2[ax];
      if (diagnostics) {
        try {
          x.model = estimation::ParseNoiseModel(model[ax]);
        } catch (const std::invalid_argument&) {
          r.Fail("has the noise model '" + model[ax] + "' in /flights/noise/model, not nk, nkgm, nkgmr or auto.");
        }
        x.at_bound = bound[ax];
        x.dof = dof[ax];
        x.chi2 = raw_chi2[ax];
        x.misfit_threshold = threshold[ax];
        x.misfit = misfit[ax] != 0;
        x.se_correlated = correlated[ax] != 0;
        for (std::size_t c = 0; c < 3; ++c) x.aicc[c] = aicc[ax * 3 + c];
      }
      x.tau = tau[ax];
      x.adev = adev[ax];
      x.ci_low = low[ax];
      x.ci_high = high[ax];
    }
    doe::IdentResult& m = f.ident;
    m.ok = ok[i] != 0;
    m.error = error[i];
    m.order = order[i];
    m.dsigma_B = dsigma[i];
    m.e_max = emax[i];
    for (int a = 0; a < doe::kAxes; ++a) {
      m.sigma_G_max[a] = sigma_g[i * doe::kAxes + a];
      m.predictor_abs_mean[a] = pmean[i * doe::kAxes + a];
      m.predictor_abs_std[a] = pstd[i * doe::kAxes + a];
    }
    m.singular_values = Eigen::Map<const Eigen::VectorXd>(sv[i].data(), static_cast<Eigen::Index>(sv[i].size()));
  }
  ReadNoiseChecks(r, id, n, [&](std::size_t i) -> doe::IdentResult& { return flights[i].ident; });

  static const char* const kMatrices[] = {"A", "B", "C", "K", "innovation_cov", "eig_A"};
  auto assign = [](doe::IdentResult& m, int which, const double* v, hsize_t rows, hsize_t cols) {
    switch (which) {
      case 0: m.A = MatrixFrom(v, rows, cols); break;
      case 1: m.B = MatrixFrom(v, rows, cols); break;
      case 2: m.C = MatrixFrom(v, rows, cols); break;
      case 3: m.K = MatrixFrom(v, rows, cols); break;
      case 4: m.innovation_cov = MatrixFrom(v, rows, cols); break;
      default: m.eig_A = EigFrom(v, rows); break;
    }
  };
  const std::string layout = r.AttrString("/flights/ident", "layout");
  if (layout == "stacked") {
    const std::vector<signed char> has = r.Flags(id + "has_model", {n});
    for (int which = 0; which < 6; ++which) {
      const std::string name = id + kMatrices[which];
      const Dims dims = r.ShapeOf(name);
      if (dims.size() != 3 || dims[0] != n || (which == 5 && dims[2] != 2)) {
        r.Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected " + std::to_string(n) +
               (which == 5 ? " x n x 2." : " x rows x cols."));
      }
      const std::vector<double> v = r.Doubles(name, dims);
      const std::size_t each = dims[1] * dims[2];
      for (std::size_t i = 0; i < n; ++i) {
        if (has[i]) assign(flights[i].ident, which, v.data() + i * each, dims[1], dims[2]);
      }
    }
  } else if (layout == "per_flight") {
    for (std::size_t i = 0; i < n; ++i) {
      char group[64];
      std::snprintf(group, sizeof group, "/flights/ident/models/%06zu/", i);
      for (int which = 0; which < 6; ++which) {
        const std::string name = group + std::string(kMatrices[which]);
        const Dims dims = r.ShapeOf(name);
        if (dims.size() != 2 || (which == 5 && dims[1] != 2)) {
          r.Fail("has '" + name + "' of shape " + DimsText(dims) + ", expected " + (which == 5 ? "n x 2." : "rows x cols."));
        }
        const std::vector<double> v = r.Doubles(name, dims);
        assign(flights[i].ident, which, v.data(), dims[0], dims[1]);
      }
    }
  } else {
    r.Fail("has the layout '" + layout + "' on /flights/ident, not 'stacked' or 'per_flight'.");
  }
  ReadStateSpaceTruth(r, n, flights);
  ReadIdentVariants(r, n, flights);
  // The primary variant is the primary identification (its singular values and complex
  // eigenvalues are stored only there).
  for (doe::FlightResult& f : flights) {
    if (!f.ident_variants.empty()) f.ident_variants.front().ident = f.ident;
  }
  return flights;
}

std::vector<doe::CampaignAnova> ReadAnova(const Reader& r, const std::string& group = "/anova") {
  const std::string g = group + "/";
  const Dims c_dims = r.ShapeOf(g + "campaign");
  if (c_dims.size() != 1) r.Fail("has '" + g + "campaign' that is not one-dimensional.");
  const hsize_t nc = c_dims[0];
  const std::vector<int> campaign = r.Ints(g + "campaign", {nc});
  const std::vector<std::string> responses = r.StringList(g + "response_names"),
                                 sources = r.StringList(g + "source_names");
  const hsize_t nj = responses.size(), ns = sources.size();
  const Dims cj = {nc, nj}, cjs = {nc, nj, ns};
  const std::vector<signed char> ok = r.Flags(g + "ok", cj);
  const std::vector<std::string> error = r.Strings(g + "error", cj), rname = r.Strings(g + "residual_name", cj);
  const std::vector<int> count = r.Ints(g + "source_count", cj);
  const std::vector<double> ss = r.Doubles(g + "ss", cjs), df = r.Doubles(g + "df", cjs),
                            ms = r.Doubles(g + "ms", cjs), f = r.Doubles(g + "f", cjs), p = r.Doubles(g + "p", cjs),
                            rss = r.Doubles(g + "residual_ss", cj), rdf = r.Doubles(g + "residual_df", cj),
                            rms = r.Doubles(g + "residual_ms", cj), rf = r.Doubles(g + "residual_f", cj),
                            rp = r.Doubles(g + "residual_p", cj);
  // The corrected total and λ came later; older files read back NaN.
  const bool has_lambda = r.Exists(g + "lambda");
  const std::vector<double> lambda = has_lambda ? r.Doubles(g + "lambda", cj) : std::vector<double>(nc * nj, kNaN);
  const bool has_total = r.Exists(g + "total_ss");
  const std::vector<double> tss = has_total ? r.Doubles(g + "total_ss", cj) : std::vector<double>(nc * nj, kNaN),
                            tdf = has_total ? r.Doubles(g + "total_df", cj) : std::vector<double>(nc * nj, kNaN);
  std::vector<doe::CampaignAnova> out(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    out[c].campaign = campaign[c];
    for (std::size_t j = 0; j < nj; ++j) {
      const std::size_t at = c * nj + j;
      doe::ResponseAnova a;
      a.response = responses[j];
      a.ok = ok[at] != 0;
      a.error = error[at];
      if (count[at] < 0 || static_cast<hsize_t>(count[at]) > ns) {
        r.Fail("has " + g + "source_count " + std::to_string(count[at]) + " outside 0 … " + std::to_string(ns) + ".");
      }
      for (int k = 0; k < count[at]; ++k) {
        const std::size_t s = at * ns + k;
        a.sources.push_back({.name = sources[k], .ss = ss[s], .df = df[s], .ms = ms[s], .f = f[s], .p = p[s]});
      }
      a.residual = {.name = rname[at], .ss = rss[at], .df = rdf[at], .ms = rms[at], .f = rf[at], .p = rp[at]};
      a.lambda = lambda[at];
      a.total = {.name = "Total", .ss = tss[at], .df = tdf[at], .ms = kNaN, .f = kNaN, .p = kNaN};
      out[c].responses.push_back(std::move(a));
    }
  }
  return out;
}

// Campaigns are 0-based in every message, as in the file (README, "Files and indices").
std::string FlightName(int campaign, int run) {
  return "(campaign " + std::to_string(campaign) + ", run " + std::to_string(run) + ")";
}

}  // namespace

void CampaignFileLayout::Add(const doe::FlightResult& f) {
  for (const doe::AxisNoiseResult& a : f.noise) {
    if (a.adev.size() != a.tau.size() || a.ci_low.size() != a.tau.size() || a.ci_high.size() != a.tau.size()) {
      throw CampaignFileError("The Allan deviation of flight (campaign " + std::to_string(f.campaign) + ", run " +
                              std::to_string(f.run) + ") has tau, adev, ci_low, ci_high of different lengths.");
    }
    allan_values += a.tau.size();
  }
  singular_values += static_cast<std::uint64_t>(f.ident.singular_values.size());
  rpe_lengths = std::max(rpe_lengths, f.trajectory.rpe.size());

  const doe::StateSpaceTruth& t = f.state_space_truth;
  state_space = state_space || t.present;
  Widen(state_space_matrices[0], t.A);
  Widen(state_space_matrices[1], t.B);
  Widen(state_space_matrices[2], t.C);
  Widen(state_space_matrices[3], t.K);
  Widen(state_space_matrices[4], t.innovation_cov);

  // The variants every flight shares, in the same order, or none.
  if (!variants_differ) {
    const auto& mine = f.ident_variants;
    bool same = !mine.empty() && (flights == 0 || mine.size() == variants.size());
    for (std::size_t k = 0; same && flights > 0 && k < mine.size(); ++k) {
      same = mine[k].method == variants[k].method && mine[k].input == variants[k].input;
    }
    if (!same) {
      variants_differ = true;
      variants.clear();
    } else {
      if (flights == 0) {
        for (const doe::IdentVariant& v : mine) variants.push_back(Variant{.method = v.method, .input = v.input});
      }
      for (std::size_t k = 0; k < mine.size(); ++k) {
        const doe::IdentResult& id = mine[k].ident;
        std::vector<Shape>& m = variants[k].matrices;
        Widen(m[0], id.A);
        Widen(m[1], id.B);
        Widen(m[2], id.C);
        Widen(m[3], id.K);
        Widen(m[4], id.innovation_cov);
        variants[k].eig_abs = std::max<std::int64_t>(variants[k].eig_abs, mine[k].eig_abs.size());
        variants[k].eig_abs_true = std::max<std::int64_t>(variants[k].eig_abs_true, mine[k].eig_abs_true.size());
      }
    }
  }

  // The stacked layout holds while every flight with a model has the same shapes and every flight
  // without one has none at all (a B or C with a zero dimension but not 0 × 0 would not come back).
  if (!stack_differs) {
    const doe::IdentResult& id = f.ident;
    const std::vector<Shape> s = ModelShapes(id);
    if (!HasModel(id)) {
      stack_differs = !id.eig_A.empty() ||
                      std::any_of(s.begin(), s.begin() + 5, [](const Shape& x) { return x.first != 0 || x.second != 0; });
    } else if (!stack || stack->empty()) {
      stack = s;
    } else {
      stack_differs = *stack != s;
    }
  }
  ++flights;
}

struct CampaignFileWriter::State {
  State(const std::string& path, const CampaignFileLayout& l) : target(path), partial(path + ".partial"), w(path), layout(l) {}
  ~State() {
    if (finished) return;
    const QuietHdf5 quiet;
    // A full disk: free the partial file's blocks first, so that closing (which flushes HDF5's
    // metadata) cannot fail on the same full disk and leave HDF5 a file to flush again at exit.
    if (file) ::truncate(partial.c_str(), 0);
    series.reset();
    file.reset();
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
  }
  // Flushes what HDF5 holds to the file and checks it: a full disk is reported here, by name.
  void Flush(bool sync) const {
    errno = 0;
    if (H5Fflush(file->get(), H5F_SCOPE_LOCAL) < 0) w.FailWrite("flush the file");
    if (!sync) return;
    void* handle = nullptr;
    if (H5Fget_vfd_handle(file->get(), H5P_DEFAULT, &handle) < 0 || handle == nullptr) return;
    // Space on some file systems (NFS, delayed allocation) is only claimed at fsync or close.
    const int fd = *static_cast<int*>(handle);
    errno = 0;
    if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) w.FailWrite("sync the file");
  }

  std::string target, partial;
  Writer w;
  CampaignFileLayout layout;
  std::optional<Handle> file;
  std::map<std::string, hsize_t> flat_written;
  hsize_t written = 0;
  bool flights_created = false;
  bool finished = false;
  std::optional<std::pair<int, int>> last;  // (campaign, run) of the last flight written
  std::optional<CampaignAnovaLayout> anova_layout;  // set by BeginAnovas
  std::vector<hsize_t> anovas_written;  // per group: /anova, then each transform
  bool anovas_created = false;
  std::map<std::string, hsize_t> no_flat_values;  // the ANOVA groups have no ragged arrays
  std::optional<Handle> series;  // /series, created by the first AddSeries
  long long series_count = 0;
};

CampaignFileWriter::CampaignFileWriter(const std::string& path, const doe::CampaignResults& header,
                                       const CampaignFileLayout& layout)
    : state_(std::make_unique<State>(path, layout)) {
  const QuietHdf5 quiet;
  State& s = *state_;
  // A regular file left by a killed run is removed and a symbolic link refused, then the file is
  // created exclusively (O_EXCL): HDF5 would otherwise follow a planted link and overwrite its target.
  try {
    PreparePartialPath(s.partial);
  } catch (const std::runtime_error& e) {
    throw CampaignFileError("Cannot write the campaign file '" + path + "': " + e.what());
  }
  errno = 0;
  const Handle access(ChecksummedFileAccess(), H5Pclose,
                      "Cannot write the campaign file '" + path + "': HDF5 could not set up the file format.");
  const hid_t id = H5Fcreate(s.partial.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, access.get());
  if (id < 0) {
    const int error = errno;
    throw CampaignFileError("Cannot write the campaign file '" + path + "': creating '" + s.partial + "' failed (" +
                            (error ? std::strerror(error) : "HDF5 could not create it") + ").");
  }
  s.file.emplace(id, H5Fclose, "");
  s.w.SetFactors(header.design);
  WriteRootAttributes(s.w, id, header, layout.flights);
  WriteDesign(s.w, id, header.design);
  s.Flush(false);
}

CampaignFileWriter::~CampaignFileWriter() = default;

void CampaignFileWriter::AddFlights(const std::vector<doe::FlightResult>& flights) {
  const QuietHdf5 quiet;
  State& s = *state_;
  if (s.finished) throw CampaignFileError("The campaign file '" + s.target + "' is finished; no flight can be added.");
  if (flights.empty() && s.flights_created) return;
  if (s.written + flights.size() > s.layout.flights) {
    throw CampaignFileError("Cannot write the campaign file '" + s.target + "': " +
                            std::to_string(s.written + flights.size()) + " flights for a layout of " +
                            std::to_string(s.layout.flights) + ".");
  }
  for (const doe::FlightResult& f : flights) {
    const std::pair<int, int> key(f.campaign, f.run);
    if (s.last && !(*s.last < key)) {
      throw CampaignFileError("Cannot write the campaign file '" + s.target + "': " + FlightLabel(f) +
                              " comes after (campaign " + std::to_string(s.last->first + 1) + ", run " +
                              std::to_string(s.last->second) + "), out of (campaign, run) order.");
    }
    s.last = key;
  }
  const RowWriter rows(s.w, !s.flights_created, s.layout.flights, s.written, s.flat_written);
  WriteFlights(rows, s.file->get(), flights, s.layout);
  s.flights_created = true;
  s.written += flights.size();
  s.Flush(false);
}

void CampaignFileWriter::BeginAnovas(const CampaignAnovaLayout& layout) {
  const QuietHdf5 quiet;
  State& s = *state_;
  if (s.anova_layout) throw CampaignFileError("The ANOVAs of the campaign file '" + s.target + "' were begun twice.");
  const Writer& w = s.w;
  Handle anova = w.Group(s.file->get(), "anova");
  w.AttrString(anova.get(), "transform", layout.transform);
  if (!layout.transforms.empty()) {
    Handle g = w.Group(s.file->get(), "anova_transforms");
    std::string names;
    for (const auto& [name, group] : layout.transforms) {
      if (name.empty() || name.find('/') != std::string::npos) {
        throw CampaignFileError("The transform name '" + name + "' cannot name an HDF5 group.");
      }
      names += (names.empty() ? "" : ",") + name;
      w.Group(g.get(), name);
    }
    w.AttrString(g.get(), "transforms", names);
  }
  s.anova_layout = layout;
  s.anovas_written.assign(1 + layout.transforms.size(), 0);
}

void CampaignFileWriter::AddAnovas(const std::vector<doe::CampaignAnova>& anova,
                                   const std::vector<doe::TransformedAnova>& transforms) {
  const QuietHdf5 quiet;
  State& s = *state_;
  if (!s.anova_layout) throw CampaignFileError("The ANOVAs of the campaign file '" + s.target + "' were not begun.");
  const CampaignAnovaLayout& layout = *s.anova_layout;
  if (transforms.size() != layout.transforms.size()) {
    throw CampaignFileError("Cannot write the campaign file '" + s.target + "': ANOVAs under " +
                            std::to_string(transforms.size()) + " transforms for a layout of " +
                            std::to_string(layout.transforms.size()) + ".");
  }
  const bool first = !s.anovas_created;
  // Group 0 is /anova, group 1 + t the transform t of /anova_transforms.
  const auto write = [&](std::size_t group, const std::string& at, const std::vector<doe::CampaignAnova>& rows,
                         const AnovaGroupLayout& shape) {
    hsize_t& written = s.anovas_written[group];
    if (written + rows.size() > shape.campaigns) {
      throw CampaignFileError("Cannot write the campaign file '" + s.target + "': " +
                              std::to_string(written + rows.size()) + " campaign ANOVAs in " + at + " for a layout of " +
                              std::to_string(shape.campaigns) + ".");
    }
    if (rows.empty() && !first) return;
    Handle g(H5Gopen2(s.file->get(), at.c_str(), H5P_DEFAULT), H5Gclose, "Cannot reopen " + at + " of '" + s.target + "'.");
    WriteAnovaRows(RowWriter(s.w, first, shape.campaigns, written, s.no_flat_values), g.get(), rows, shape);
    written += rows.size();
  };
  write(0, "/anova", anova, layout.anova);
  for (std::size_t t = 0; t < transforms.size(); ++t) {
    const auto& [name, shape] = layout.transforms[t];
    if (transforms[t].transform != name) {
      throw CampaignFileError("Cannot write the campaign file '" + s.target + "': ANOVAs under '" +
                              transforms[t].transform + "' where the layout has '" + name + "'.");
    }
    write(1 + t, "/anova_transforms/" + name, transforms[t].anova, shape);
  }
  s.anovas_created = true;
  s.Flush(false);
}

void CampaignFileWriter::AddSeries(const FlightSeries& series) {
  State& s = *state_;
  const QuietHdf5 quiet;
  if (!s.series) {
    s.series.emplace(s.w.Group(s.file->get(), "series"));
    s.w.AttrString(s.series->get(), "format", "vodoe-series");
    s.w.AttrInt(s.series->get(), "version", 1);
  }
  if (H5Lexists(s.series->get(), series.flight.c_str(), H5P_DEFAULT) > 0) {
    throw CampaignFileError("Cannot write the campaign file '" + s.target + "': the series of " + series.flight +
                            " were added twice.");
  }
  const Handle g = s.w.Group(s.series->get(), series.flight);
  s.w.AttrInt(g.get(), "campaign", series.campaign);
  s.w.AttrInt(g.get(), "run", series.run);
  s.w.AttrInt(g.get(), "design_point", series.design_point);
  s.w.AttrInt(g.get(), "replicate", series.replicate);
  s.w.Attr(g.get(), "rate", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &series.rate_hz);
  const auto rows = [&](const char* name, const Eigen::MatrixXd& m) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
    s.w.Data(g.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
             {static_cast<hsize_t>(rm.rows()), static_cast<hsize_t>(rm.cols())}, rm.data());
  };
  s.w.Data(g.get(), "t", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {static_cast<hsize_t>(series.t.size())}, series.t.data());
  rows("vo_position", series.vo_position);
  rows("true_position", series.true_position);
  rows("vo_error", series.vo_error);
  ++s.series_count;
}

void CampaignFileWriter::Finish() {
  State& s = *state_;
  if (s.series) {
    s.w.AttrInt(s.series->get(), "flights", s.series_count);
    s.series.reset();  // closed before the file, whose close would otherwise wait for it
  }
  if (!s.anova_layout) throw CampaignFileError("The ANOVAs of the campaign file '" + s.target + "' were not begun.");
  AddFlights({});  // a file of no flights still has every dataset of /flights
  if (!s.anovas_created) {
    std::vector<doe::TransformedAnova> none;
    for (const auto& [name, group] : s.anova_layout->transforms) none.push_back({.transform = name, .anova = {}});
    AddAnovas({}, none);
  }
  const QuietHdf5 quiet;
  if (s.written != s.layout.flights) {
    throw CampaignFileError("Cannot write the campaign file '" + s.target + "': " + std::to_string(s.written) +
                            " of the layout's " + std::to_string(s.layout.flights) + " flights were added.");
  }
  for (std::size_t group = 0; group < s.anovas_written.size(); ++group) {
    const AnovaGroupLayout& shape = group == 0 ? s.anova_layout->anova : s.anova_layout->transforms[group - 1].second;
    if (s.anovas_written[group] != shape.campaigns) {
      throw CampaignFileError("Cannot write the campaign file '" + s.target + "': " +
                              std::to_string(s.anovas_written[group]) + " of the layout's " +
                              std::to_string(shape.campaigns) + " campaign ANOVAs were added.");
    }
  }
  s.Flush(true);
  errno = 0;
  const hid_t id = s.file->release();
  s.file.reset();
  if (H5Fclose(id) < 0) {
    ::truncate(s.partial.c_str(), 0);  // the blocks freed, as in ~State
    s.w.FailWrite("close the file");
  }
  std::error_code ec;
  std::filesystem::rename(s.partial, s.target, ec);
  if (ec) throw CampaignFileError("Cannot rename '" + s.partial + "' to '" + s.target + "' (" + ec.message() + ").");
  s.finished = true;
}

void CampaignFileWriter::Finish(const std::vector<doe::CampaignAnova>& anova, const std::string& anova_transform,
                                const std::vector<doe::TransformedAnova>& anova_transforms) {
  CampaignAnovaLayout layout{.anova = AnovaLayoutOf(anova), .transform = anova_transform, .transforms = {}};
  for (const doe::TransformedAnova& t : anova_transforms) layout.transforms.emplace_back(t.transform, AnovaLayoutOf(t.anova));
  BeginAnovas(layout);
  AddAnovas(anova, anova_transforms);
  Finish();
}

void WriteCampaignHdf5(const std::string& path, const doe::CampaignResults& results) {
  CampaignFileLayout layout;
  for (const doe::FlightResult& f : results.flights) layout.Add(f);
  CampaignFileWriter file(path, results, layout);
  file.AddFlights(results.flights);
  file.Finish(results.anova, results.anova_transform, results.anova_transforms);
}

doe::CampaignResults ReadCampaignHdf5(const std::string& path) {
  const QuietHdf5 quiet;
  // The cause open(2) gives first: a file this process may not read is not "not an HDF5 file".
  if (const std::string why = doe::WhyUnreadable(path); !why.empty()) {
    throw CampaignFileError("The campaign file '" + path + "' cannot be opened for reading: " + why + ".");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw CampaignFileError("The file '" + path + "' is not an HDF5 file; give a results file written by `vodoe run`.");
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
              "The campaign file '" + path + "' cannot be opened: it is truncated or damaged (was its writer killed, "
              "or the copy cut short?).");
  const Reader r(path, file.get());
  if (H5Aexists(file.get(), "format") <= 0) {
    r.Fail("has no 'format' attribute: it is an HDF5 file but not a vodoe campaign file.");
  }
  const std::string format = r.AttrString("/", "format");
  if (format != kFormat) {
    r.Fail("has the format '" + format + "', not '" + kFormat + "'" +
           (format == "vodoe-flight" ? " (it is a `vodoe simulate` flight file)" : "") + ".");
  }
  const long long version = r.AttrInt("/", "version");
  if (version != kVersion) {
    r.Fail("has version " + std::to_string(version) + "; this vodoe reads version " + std::to_string(kVersion) + ".");
  }
  doe::CampaignResults out;
  out.scenario_name = r.AttrString("/", "scenario_name");
  out.scenario_text = r.AttrString("/", "scenario_text");
  out.seed = r.AttrUInt64("/", "seed");
  out.campaigns = ToInt(r.AttrInt("/", "campaigns"), r, "campaigns");
  const std::string model = r.AttrString("/", "noise_model");
  try {
    out.noise_model = estimation::ParseNoiseModel(model);
  } catch (const std::exception&) {
    r.Fail("has the noise_model '" + model + "', not nk, nkgm or nkgmr.");
  }
  out.anova_model = r.AttrString("/", "anova_model");
  out.shard_index = ToInt(r.AttrInt("/", "shard_index"), r, "shard_index");
  out.shard_count = ToInt(r.AttrInt("/", "shard_count"), r, "shard_count");
  out.vodoe_version = r.AttrString("/", "vodoe_version");
  // Files written before flight reuse existed have no attribute: every flight was flown.
  if (H5Aexists(file.get(), "flight_reuse") > 0) {
    out.flight_reuse = r.AttrString("/", "flight_reuse");
    if (out.flight_reuse != "none" && out.flight_reuse != "cell") {
      r.Fail("has the flight_reuse '" + out.flight_reuse + "', not none or cell.");
    }
    out.flight_reuse_block = ToInt(r.AttrInt("/", "flight_reuse_block"), r, "flight_reuse_block");
  }
  const long long n = r.AttrInt("/", "flights");
  if (n < 0) r.Fail("has a negative flight count.");
  out.design = ReadDesign(r);
  out.flights = ReadFlights(r, static_cast<hsize_t>(n));
  out.anova = ReadAnova(r);
  if (H5Aexists_by_name(file.get(), "/anova", "transform", H5P_DEFAULT) > 0) out.anova_transform = r.AttrString("/anova", "transform");
  if (r.Exists("/anova_transforms")) {
    std::stringstream names(r.AttrString("/anova_transforms", "transforms"));
    for (std::string name; std::getline(names, name, ',');) {
      out.anova_transforms.push_back({.transform = name, .anova = ReadAnova(r, "/anova_transforms/" + name)});
    }
  }
  return out;
}

doe::CampaignResults MergeCampaignShards(const std::vector<doe::CampaignResults>& shards,
                                         const std::vector<std::string>& names, std::int64_t sweep_flight_offset) {
  if (shards.empty()) throw CampaignFileError("No shard files to merge; give the .h5 files of every shard.");
  auto name = [&](std::size_t i) {
    return i < names.size() ? "'" + names[i] + "'" : "shard " + std::to_string(i + 1);
  };
  const doe::CampaignResults& first = shards.front();
  for (std::size_t i = 1; i < shards.size(); ++i) {
    const doe::CampaignResults& s = shards[i];
    auto differ = [&](const std::string& field, const std::string& a, const std::string& b) {
      throw CampaignFileError(name(i) + " has " + field + " " + b + " but " + name(0) + " has " + a +
                              "; only shards of one `vodoe run` (same scenario, seed, --campaigns, options and "
                              "--shard count) can be merged.");
    };
    if (s.scenario_name != first.scenario_name) differ("scenario_name", "'" + first.scenario_name + "'", "'" + s.scenario_name + "'");
    if (s.scenario_text != first.scenario_text) {
      throw CampaignFileError(name(i) + " was run from another scenario text than " + name(0) +
                              " (same name '" + s.scenario_name + "'); only shards of one `vodoe run` can be merged.");
    }
    if (s.seed != first.seed) differ("seed", std::to_string(first.seed), std::to_string(s.seed));
    if (s.campaigns != first.campaigns) differ("campaigns", std::to_string(first.campaigns), std::to_string(s.campaigns));
    if (s.noise_model != first.noise_model) {
      differ("noise_model", estimation::NoiseModelName(first.noise_model), estimation::NoiseModelName(s.noise_model));
    }
    if (s.anova_model != first.anova_model) differ("anova_model", first.anova_model, s.anova_model);
    if (s.flight_reuse != first.flight_reuse || s.flight_reuse_block != first.flight_reuse_block) {
      differ("flight_reuse", first.flight_reuse + " (block " + std::to_string(first.flight_reuse_block) + ")",
             s.flight_reuse + " (block " + std::to_string(s.flight_reuse_block) + ")");
    }
    if (s.shard_count != first.shard_count) {
      differ("shard count", std::to_string(first.shard_count), std::to_string(s.shard_count));
    }
    if (s.vodoe_version != first.vodoe_version) {
      differ("vodoe_version", "'" + first.vodoe_version + "'", "'" + s.vodoe_version + "'");
    }
    if (s.design.runs.size() != first.design.runs.size()) {
      differ("a run sheet of", std::to_string(first.design.runs.size()) + " runs", std::to_string(s.design.runs.size()) + " runs");
    }
  }
  doe::CampaignResults merged = first;
  merged.shard_index = 0;
  merged.shard_count = 1;
  merged.anova.clear();
  merged.anova_transforms.clear();
  merged.flights.clear();
  // (campaign, run) -> the shard holding it.
  std::map<std::pair<int, int>, std::size_t> holder;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    for (const doe::FlightResult& f : shards[i].flights) {
      const auto [it, inserted] = holder.emplace(std::make_pair(f.campaign, f.run), i);
      if (!inserted) {
        throw CampaignFileError("The flight " + FlightName(f.campaign, f.run) + " is in " +
                                (it->second == i ? name(i) + " twice" : "both " + name(it->second) + " and " + name(i)) +
                                "; merge each shard once (--shard I/N with distinct I).");
      }
      merged.flights.push_back(f);
    }
  }
  // Every flight of every campaign must be there; the index of a missing one says which shard
  // (flight i, in (campaign, run) order, belongs to shard i % count) was not given or not finished.
  std::vector<std::string> missing;
  std::size_t missing_count = 0;
  std::set<std::pair<int, int>> expected;
  const std::size_t runs = first.design.runs.size();
  for (int c = 0; c < first.campaigns; ++c) {
    for (std::size_t k = 0; k < runs; ++k) {
      const int run = first.design.runs[k].run;
      expected.emplace(c, run);
      if (holder.count({c, run})) continue;
      if (++missing_count <= 10) {
        const std::int64_t index = static_cast<std::int64_t>(c * runs + k) + std::max<std::int64_t>(0, sweep_flight_offset);
        missing.push_back(FlightName(c, run) + " of " + (sweep_flight_offset >= 0 ? "sweep shard " : "shard ") +
                          std::to_string(index % first.shard_count + 1) + "/" + std::to_string(first.shard_count));
      }
    }
  }
  for (const auto& [key, shard] : holder) {
    if (!expected.count(key)) {
      throw CampaignFileError("The flight " + FlightName(key.first, key.second) + " in " + name(shard) +
                              " is not in the campaign run (" + std::to_string(first.campaigns) + " campaigns of " +
                              std::to_string(runs) + " runs); the shard is inconsistent.");
    }
  }
  if (missing_count > 0) {
    std::string list;
    for (std::size_t i = 0; i < missing.size(); ++i) list += (i ? ", " : "") + missing[i];
    if (missing_count > missing.size()) list += ", …";
    throw CampaignFileError(std::to_string(missing_count) + " of " + std::to_string(expected.size()) +
                            " flights are missing: " + list +
                            "; give every shard's file, and finish unfinished shards with " +
                            (sweep_flight_offset >= 0 ? "`vodoe sweep --shard I/N --resume`." : "`vodoe run --resume`."));
  }
  std::sort(merged.flights.begin(), merged.flights.end(), [](const doe::FlightResult& a, const doe::FlightResult& b) {
    return std::make_pair(a.campaign, a.run) < std::make_pair(b.campaign, b.run);
  });
  return merged;
}

}  // namespace vodoe::results
