#include "results/flight_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <hdf5.h>

#include "doe/flight_analysis.h"
#include "results/dataset_units.h"
#include "results/atomic_file.h"
#include "results/hdf5_checksum.h"
#include "results/hdf5_file_image.h"
#include "results/hdf5_handle.h"

namespace vodoe::results {

namespace {

// What the flight-file writer throws when an HDF5 call fails: "HDF5 could not <what>."
struct FlightHdf5Error : std::runtime_error {
  explicit FlightHdf5Error(const std::string& what) : std::runtime_error("HDF5 could not " + what + ".") {}
};
using Handle = Hdf5Handle<FlightHdf5Error>;

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5 could not " + what + ".");
}

Handle Group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create the group '" + name + "'");
}

void AttrString(hid_t obj, const char* name, const std::string& v);

// The units and frame attributes of a dataset just created (results/dataset_units.h), by its
// path below the flight's group: "/campaign_0000/vo/position" → "vo/position".
void Units(hid_t set) {
  char path[512];
  const ssize_t length = H5Iget_name(set, path, sizeof path);
  if (length <= 0 || static_cast<std::size_t>(length) >= sizeof path) return;
  const std::string full(path);
  const std::size_t second = full.find('/', 1);
  if (second == std::string::npos) return;
  const std::optional<DatasetUnits> u = FlightFileDatasetUnits(full.substr(second + 1));
  if (!u) return;
  AttrString(set, "units", u->units);
  if (!u->frame.empty()) AttrString(set, "frame", u->frame);
}

void WriteMatrix(hid_t parent, const std::string& name, const double* row_major, hsize_t rows, hsize_t cols) {
  const hsize_t dims[2] = {rows, cols};
  const int rank = cols == 0 ? 1 : 2;
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "create a dataspace for '" + name + "'");
  Handle creation(ChecksummedDatasetCreation(H5T_IEEE_F64LE, std::vector<hsize_t>(dims, dims + rank)), H5Pclose,
                  "lay out the dataset '" + name + "'");
  Handle set(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, creation.get(), H5P_DEFAULT),
             H5Dclose, "create the dataset '" + name + "'");
  Units(set.get());
  if (rows > 0) Check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, row_major), "write '" + name + "'");
}

template <typename Derived>
void WriteEigen(hid_t parent, const std::string& name, const Eigen::MatrixBase<Derived>& m, bool vector) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
  WriteMatrix(parent, name, rm.data(), rm.rows(), vector ? 0 : rm.cols());
}

void AttrDouble(hid_t obj, const char* name, double v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           std::string("create the attribute '") + name + "'");
  Check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &v), std::string("write the attribute '") + name + "'");
}

void AttrInt(hid_t obj, const char* name, long long v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           std::string("create the attribute '") + name + "'");
  Check(H5Awrite(a.get(), H5T_NATIVE_LLONG, &v), std::string("write the attribute '") + name + "'");
}

void AttrUInt64(hid_t obj, const char* name, unsigned long long v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(H5Acreate2(obj, name, H5T_STD_U64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           std::string("create the attribute '") + name + "'");
  Check(H5Awrite(a.get(), H5T_NATIVE_ULLONG, &v), std::string("write the attribute '") + name + "'");
}

Handle StringType() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "create a string type");
  Check(H5Tset_size(t.get(), H5T_VARIABLE), "make a variable-length string type");
  Check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "set UTF-8 on a string type");
  return t;
}

void AttrString(hid_t obj, const char* name, const std::string& v) {
  Handle type = StringType();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           std::string("create the attribute '") + name + "'");
  const char* p = v.c_str();
  Check(H5Awrite(a.get(), type.get(), &p), std::string("write the attribute '") + name + "'");
}

void WriteStrings(hid_t parent, const std::string& name, const std::vector<std::string>& lines) {
  Handle type = StringType();
  const hsize_t n = lines.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace for '" + name + "'");
  Handle set(H5Dcreate2(parent, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create the dataset '" + name + "'");
  Units(set.get());
  std::vector<const char*> ptrs;
  for (const auto& l : lines) ptrs.push_back(l.c_str());
  if (n > 0) Check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "write '" + name + "'");
}

void CheckCampaigns(const std::vector<sim::FlightRecord>& flights, const FlightFileInfo& info) {
  if (info.campaigns.size() != flights.size()) {
    throw std::invalid_argument("A flight file needs the campaign of every flight: " + std::to_string(flights.size()) +
                                " flights, " + std::to_string(info.campaigns.size()) + " campaigns.");
  }
}

std::string Components(const sim::VoErrorParameters& e) {
  std::string s;
  if (e.use_noise) s += "noise";
  if (e.use_state_space) s += std::string(s.empty() ? "" : ",") + "state_space";
  if (e.use_physical) s += std::string(s.empty() ? "" : ",") + "physical";
  if (e.use_spectral) s += std::string(s.empty() ? "" : ",") + "spectral";
  return s;
}

void WriteFlight(hid_t file, const sim::FlightRecord& r, const FlightFileInfo& info, const FlightFileEntry& entry,
                 const std::string& name) {
  Handle g = Group(file, name);
  // The labels of the results file (README, "Files and indices"): run 1-based, the rest 0-based.
  AttrInt(g.get(), "campaign", entry.campaign);
  AttrInt(g.get(), "run", entry.run);
  AttrInt(g.get(), "design_point", r.spec.key.design_point);
  AttrInt(g.get(), "replicate", entry.replicate);
  AttrString(g.get(), "flight", "c" + std::to_string(entry.campaign) + "-r" + std::to_string(entry.run));
  AttrInt(g.get(), "stream_replicate", r.spec.key.replicate);
  AttrString(g.get(), "cell", r.spec.cell);
  AttrString(g.get(), "status", sim::FlightStatusName(r.status));
  AttrString(g.get(), "status_message", r.status_message);
  AttrDouble(g.get(), "duration", r.duration);
  AttrDouble(g.get(), "planned_duration", r.planned_duration);
  AttrDouble(g.get(), "tracking_rms", r.tracking_rms);
  AttrDouble(g.get(), "tracking_peak", r.tracking_peak);
  AttrDouble(g.get(), "yaw_following_peak_error", r.yaw_following_peak_error);
  AttrDouble(g.get(), "height", r.spec.height);
  AttrDouble(g.get(), "tav", r.spec.tav);
  AttrInt(g.get(), "yaw_following", r.spec.yaw_following ? 1 : 0);

  Handle vo = Group(g.get(), "vo");
  AttrDouble(vo.get(), "rate", info.vo_rate_hz);
  WriteEigen(vo.get(), "t", r.vo_t, true);
  WriteEigen(vo.get(), "reference", r.vo_reference, false);
  WriteEigen(vo.get(), "truth", r.vo_truth, false);
  WriteEigen(vo.get(), "yaw", r.vo_yaw, true);
  WriteEigen(vo.get(), "position", r.vo_position, false);
  WriteEigen(vo.get(), "error", r.vo_error, false);
  WriteEigen(vo.get(), "error_noise", r.vo_error_parts.noise, false);
  WriteEigen(vo.get(), "error_state_space", r.vo_error_parts.state_space, false);
  WriteEigen(vo.get(), "error_physical", r.vo_error_parts.physical, false);

  Handle mocap = Group(g.get(), "mocap");
  AttrDouble(mocap.get(), "rate", info.mocap_rate_hz);
  WriteEigen(mocap.get(), "t", r.mocap_t, true);
  WriteEigen(mocap.get(), "position", r.mocap_position, false);
  WriteEigen(mocap.get(), "attitude", r.mocap_attitude, false);

  const sim::VoErrorParameters& e = r.spec.error;
  Handle gen = Group(g.get(), "generator");
  AttrDouble(gen.get(), "rate", e.rate);
  AttrString(gen.get(), "components", Components(e));
  AttrUInt64(gen.get(), "seed", r.spec.key.seed);
  Eigen::Matrix<double, 3, 5, Eigen::RowMajor> c;
  for (int a = 0; a < 3; ++a) c.row(a) << e.noise[a].N, e.noise[a].K, e.noise[a].T_B, e.noise[a].Q_B, e.noise[a].R;
  WriteMatrix(gen.get(), "noise_coefficients", c.data(), 3, 5);
  std::vector<std::string> adjustments;
  for (const auto& a : e.adjustments) {
    std::ostringstream s;
    s << std::setprecision(17) << a.cell << "; " << a.coefficient << "_" << sim::kAxisNames[a.axis] << " = " << a.value
      << "; " << a.action;
    adjustments.push_back(s.str());
  }
  WriteStrings(gen.get(), "policy_adjustments", adjustments);
  Handle ss = Group(gen.get(), "state_space");
  AttrDouble(ss.get(), "tav", e.state_space.variable_value);
  AttrInt(ss.get(), "used", e.use_state_space ? 1 : 0);
  AttrString(ss.get(), "input", e.state_space_input_is_truth ? "true_position" : "vo_position");
  if (e.use_state_space) {
    WriteEigen(ss.get(), "A", e.state_space.A, false);
    WriteEigen(ss.get(), "B", e.state_space.B, false);
    WriteEigen(ss.get(), "C", e.state_space.C, false);
    WriteEigen(ss.get(), "K", e.state_space.K, false);
    WriteEigen(ss.get(), "innovation_covariance", e.state_space.innovation_covariance, false);
    // The true innovation model from either identification input (the generator's own, or the
    // same loop seen from the other signal), so a user's identification can be compared directly.
    const doe::StateSpaceTruth truth = doe::StateSpaceTruthOf(e);
    for (const doe::IdentInput input : {doe::IdentInput::kVoPosition, doe::IdentInput::kTruePosition}) {
      const estimation::InnovationForm m = doe::TrueModelForInput(truth, input);
      Handle g = Group(ss.get(), "seen_from_" + doe::IdentInputName(input));
      WriteEigen(g.get(), "A", m.model.A, false);
      WriteEigen(g.get(), "B", m.model.B, false);
      WriteEigen(g.get(), "C", m.model.C, false);
      WriteEigen(g.get(), "K", m.K, false);
      WriteEigen(g.get(), "innovation_covariance", m.innovation_cov, false);
      // The minimum-phase form of the same noise: the K and Σe a fitted predictor can reach.
      const estimation::InnovationForm reachable = doe::ReachableModelForInput(truth, input);
      WriteEigen(g.get(), "K_min_phase", reachable.K, false);
      WriteEigen(g.get(), "innovation_covariance_min_phase", reachable.innovation_cov, false);
    }
  }
  Handle phys = Group(gen.get(), "physical");
  AttrInt(phys.get(), "used", e.use_physical ? 1 : 0);
  AttrDouble(phys.get(), "distance_drift", e.physical.distance_drift);
  AttrDouble(phys.get(), "yaw_drift", e.physical.yaw_drift);
  AttrDouble(phys.get(), "depth_coefficient", e.physical.depth_coefficient);
}

}  // namespace

std::string FlightGroupName(int campaign) {
  char name[32];
  std::snprintf(name, sizeof name, "campaign_%04d", campaign);
  return name;
}

std::string FlightGroupName(int campaign, int run) {
  char name[48];
  std::snprintf(name, sizeof name, "campaign_%04d_run_%04d", campaign, run);
  return name;
}

void WriteFlightCsv(const std::string& path, const std::vector<sim::FlightRecord>& flights, const FlightFileInfo& info) {
  CheckCampaigns(flights, info);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("Cannot open '" + path + "' for writing.");
  out << "campaign,t,ref_x,ref_y,ref_z,true_x,true_y,true_z,yaw,vo_x,vo_y,vo_z,err_x,err_y,err_z\n";
  out << std::setprecision(17);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const sim::FlightRecord& r = flights[i];
    for (Eigen::Index j = 0; j < r.vo_t.size(); ++j) {
      out << info.campaigns[i] << ',' << r.vo_t[j];
      for (int a = 0; a < 3; ++a) out << ',' << r.vo_reference(j, a);
      for (int a = 0; a < 3; ++a) out << ',' << r.vo_truth(j, a);
      out << ',' << r.vo_yaw[j];
      for (int a = 0; a < 3; ++a) out << ',' << r.vo_position(j, a);
      for (int a = 0; a < 3; ++a) out << ',' << r.vo_error(j, a);
      out << '\n';
    }
  }
  if (!out) throw std::runtime_error("Writing '" + path + "' failed.");
}

struct FlightHdf5Builder::State {
  Handle file;
  FlightFileInfo info;
  bool all_runs;
  long long flights = 0;
  bool first = true;
  State(const FlightFileInfo& i, bool all)
      : file(CreateInMemoryHdf5(), H5Fclose, "create a flight file in memory"), info(i), all_runs(all) {}
};

FlightHdf5Builder::FlightHdf5Builder(const FlightFileInfo& info, bool all_runs) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr dumps
  // Built in memory and written in one checked write (results/hdf5_file_image.h).
  state_ = std::make_unique<State>(info, all_runs);
  const hid_t file = state_->file.get();
  AttrString(file, "format", "vodoe-flight");
  // Version 2: 0-based campaign groups and indices (version 1 had 1-based replicate_R groups).
  AttrInt(file, "version", 2);
  AttrString(file, "scenario", info.scenario_name);
  AttrString(file, "scenario_text", info.scenario_text);
  // A file of every run has no one run, design point or replicate: each flight's group says its own.
  AttrInt(file, "run", all_runs ? 0 : info.run);
  AttrInt(file, "replicate", all_runs ? -1 : info.replicate);
  AttrString(file, "runs", all_runs ? "all" : "one");
}

FlightHdf5Builder::~FlightHdf5Builder() = default;

void FlightHdf5Builder::Add(const sim::FlightRecord& record, const FlightFileEntry& entry) {
  State& s = *state_;
  if (s.first) {
    AttrUInt64(s.file.get(), "seed", record.spec.key.seed);
    AttrInt(s.file.get(), "design_point", s.all_runs ? -1 : static_cast<long long>(record.spec.key.design_point));
    s.first = false;
  }
  WriteFlight(s.file.get(), record, s.info, entry,
              s.all_runs ? FlightGroupName(entry.campaign, entry.run) : FlightGroupName(entry.campaign));
  ++s.flights;
}

void FlightHdf5Builder::WriteTo(const std::string& path) {
  State& s = *state_;
  if (s.first) {  // no flight: the attributes a reader expects all the same
    AttrUInt64(s.file.get(), "seed", 0);
    AttrInt(s.file.get(), "design_point", s.all_runs ? -1 : 0);
    s.first = false;
  }
  AttrInt(s.file.get(), "flights", s.flights);
  const std::string error = WriteHdf5Image(s.file.get(), path);
  if (!error.empty()) throw std::runtime_error("Writing '" + path + "' failed (" + error + ").");
}

void FlightHdf5Builder::Write(const std::string& path) {
  const std::string partial = path + ".partial";
  PreparePartialPath(partial);  // a planted symbolic link there is refused, never followed
  try {
    WriteTo(partial);
    std::filesystem::rename(partial, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
}

void WriteFlightHdf5(const std::string& path, const std::vector<sim::FlightRecord>& flights,
                     const FlightFileInfo& info) {
  CheckCampaigns(flights, info);
  FlightHdf5Builder file(info, false);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    file.Add(flights[i], {.campaign = info.campaigns[i], .run = info.run, .replicate = info.replicate});
  }
  file.WriteTo(path);
}

void WriteFlightFile(const std::string& path, const std::vector<sim::FlightRecord>& flights,
                     const FlightFileInfo& info) {
  auto ends = [&](const std::string& suffix) {
    return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  const bool csv = ends(".csv");
  if (!csv && !ends(".h5") && !ends(".hdf5")) {
    throw std::invalid_argument("The output file '" + path + "' must end in .csv, .h5 or .hdf5.");
  }
  // Written beside the target and renamed into place, so that a failure or a kill half-way
  // never leaves a truncated file where a good one stood.
  const std::string partial = path + ".partial";
  PreparePartialPath(partial);  // a planted symbolic link there is refused, never followed
  try {
    if (csv) {
      WriteFlightCsv(partial, flights, info);
    } else {
      WriteFlightHdf5(partial, flights, info);
    }
    std::filesystem::rename(partial, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
}

Hdf5Dataset ReadHdf5Dataset(const std::string& path, const std::string& dataset) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open the file '" + path + "'");
  Handle set(H5Dopen2(file.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose,
             "open the dataset '" + dataset + "' in '" + path + "'");
  Handle space(H5Dget_space(set.get()), H5Sclose, "read the shape of '" + dataset + "'");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(std::max(rank, 0));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  Hdf5Dataset out;
  std::size_t n = 1;
  for (hsize_t d : dims) {
    out.dims.push_back(d);
    n *= d;
  }
  out.values.resize(n);
  if (n > 0 && H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) < 0) {
    if (Hdf5ChecksumFailed()) throw std::runtime_error("The flight file '" + path + "' " + ChecksumFailureText(dataset));
    Check(-1, "read '" + dataset + "'");
  }
  return out;
}

std::string ReadHdf5StringAttribute(const std::string& path, const std::string& object, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open the file '" + path + "'");
  Handle attr(H5Aopen_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "open the attribute '" + name + "' of '" + object + "'");
  Handle type = StringType();
  char* value = nullptr;
  Check(H5Aread(attr.get(), type.get(), &value), "read the attribute '" + name + "'");
  std::string s = value ? value : "";
  H5free_memory(value);
  return s;
}

}  // namespace vodoe::results
