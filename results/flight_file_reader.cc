#include "results/flight_file_reader.h"

#include <stdexcept>

#include <hdf5.h>

#include "doe/flight_analysis.h"
#include "results/hdf5_checksum.h"
#include "results/hdf5_group_members.h"
#include "results/hdf5_handle.h"

namespace vodoe::results {
namespace {

struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
using Handle = Hdf5Handle<ReadError>;

Handle Open(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr dumps
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                "The flight file '" + path + "' cannot be opened as an HDF5 file.");
}

bool HasAttribute(hid_t object, const char* name) { return H5Aexists(object, name) > 0; }

std::string StringAttribute(hid_t object, const char* name, const std::string& where) {
  Handle a(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, where + " has no attribute '" + name + "'.");
  Handle type(H5Aget_type(a.get()), H5Tclose, where + ": the attribute '" + name + "' has no type.");
  if (H5Tget_class(type.get()) != H5T_STRING) throw ReadError(where + ": the attribute '" + name + "' is not a string.");
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose, "HDF5 could not create a string type.");
    H5Tset_size(memory.get(), H5T_VARIABLE);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
    char* value = nullptr;
    if (H5Aread(a.get(), memory.get(), &value) < 0) throw ReadError(where + ": the attribute '" + name + "' cannot be read.");
    std::string s = value ? value : "";
    H5free_memory(value);
    return s;
  }
  std::string s(H5Tget_size(type.get()), '\0');
  if (H5Aread(a.get(), type.get(), s.data()) < 0) throw ReadError(where + ": the attribute '" + name + "' cannot be read.");
  return s.substr(0, s.find('\0'));
}

double NumberAttribute(hid_t object, const char* name, const std::string& where) {
  Handle a(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, where + " has no attribute '" + name + "'.");
  double v = 0.0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) throw ReadError(where + ": the attribute '" + name + "' is not a number.");
  return v;
}

int IntAttribute(hid_t object, const char* name, const std::string& where) {
  return static_cast<int>(NumberAttribute(object, name, where));
}

// A dataset of `cols` columns (rows × cols, stored row-major), or a vector when cols is 0.
Eigen::MatrixXd Matrix(hid_t parent, const std::string& name, const std::string& where, Eigen::Index cols) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, where + " has no dataset '" + name + "'.");
  Handle space(H5Dget_space(set.get()), H5Sclose, where + ": the shape of '" + name + "' cannot be read.");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  if (rank < 1 || rank > 2) throw ReadError(where + ": '" + name + "' is not a vector or a matrix.");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  const Eigen::Index rows = static_cast<Eigen::Index>(dims[0]);
  const Eigen::Index width = rank == 2 ? static_cast<Eigen::Index>(dims[1]) : 1;
  if (cols > 0 && width != cols) {
    throw ReadError(where + ": '" + name + "' has " + std::to_string(width) + " columns, not " + std::to_string(cols) + ".");
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rows, width);
  if (m.size() > 0 && H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data()) < 0) {
    if (Hdf5ChecksumFailed()) throw ReadError(where + " " + ChecksumFailureText(name));
    throw ReadError(where + ": '" + name + "' cannot be read as numbers.");
  }
  return m;
}

}  // namespace

FlightFileReader::FlightFileReader(const std::string& path) : path_(path) {
  try {
    const Handle file = Open(path);
    const std::string where = "The flight file '" + path + "'";
    if (!HasAttribute(file.get(), "format") || StringAttribute(file.get(), "format", where) != "vodoe-flight") {
      throw ReadError(where + " is not a vodoe flight file (no attribute format = \"vodoe-flight\"; write one with "
                      "vodoe simulate --out F.h5).");
    }
    for (const std::string& group : Hdf5GroupMembers(file.get())) {
      H5O_info_t info;
      if (H5Oget_info_by_name(file.get(), group.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_GROUP) continue;
      const Handle g(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT), H5Gclose, where + ": the group '" + group + "' cannot be opened.");
      const std::string at = where + ", group '" + group + "'";
      // Files written before the attribute `flight` name it by its campaign and run alone.
      const std::string name = HasAttribute(g.get(), "flight")
                                   ? StringAttribute(g.get(), "flight", at)
                                   : "c" + std::to_string(IntAttribute(g.get(), "campaign", at)) + "-r" +
                                         std::to_string(IntAttribute(g.get(), "run", at));
      if (!groups_.emplace(name, group).second) {
        throw ReadError(where + " holds the flight " + name + " twice (groups '" + groups_.at(name) + "' and '" + group + "').");
      }
      names_.push_back(name);
    }
  } catch (const ReadError& e) {
    throw std::runtime_error(e.what());
  }
}

doe::FlightWithTruth FlightFileReader::Read(const std::string& flight) const {
  const auto it = groups_.find(flight);
  if (it == groups_.end()) throw std::runtime_error("The flight file '" + path_ + "' has no flight " + flight + ".");
  try {
    const Handle file = Open(path_);
    const std::string where = "The flight file '" + path_ + "', group '" + it->second + "'";
    const Handle g(H5Gopen2(file.get(), it->second.c_str(), H5P_DEFAULT), H5Gclose, where + " cannot be opened.");
    doe::FlightWithTruth f;
    f.name = flight;
    f.campaign = IntAttribute(g.get(), "campaign", where);
    f.run = IntAttribute(g.get(), "run", where);
    f.design_point = IntAttribute(g.get(), "design_point", where);
    f.replicate = IntAttribute(g.get(), "replicate", where);
    f.status = StringAttribute(g.get(), "status", where);
    const Handle vo(H5Gopen2(g.get(), "vo", H5P_DEFAULT), H5Gclose, where + " has no group 'vo'.");
    f.rate_hz = NumberAttribute(vo.get(), "rate", where + "/vo");
    f.vo_position = Matrix(vo.get(), "position", where + "/vo", 3);
    f.true_position = Matrix(vo.get(), "truth", where + "/vo", 3);
    f.vo_error = Matrix(vo.get(), "error", where + "/vo", 3);
    if (f.true_position.rows() != f.vo_position.rows() || f.vo_error.rows() != f.vo_position.rows()) {
      throw ReadError(where + "/vo: position, truth and error do not have the same number of rows.");
    }
    // The generator: as doe::StateSpaceTruthOf reads sim::VoErrorParameters.
    const Handle gen(H5Gopen2(g.get(), "generator", H5P_DEFAULT), H5Gclose, where + " has no group 'generator'.");
    const std::string components = StringAttribute(gen.get(), "components", where + "/generator");
    const Handle ss(H5Gopen2(gen.get(), "state_space", H5P_DEFAULT), H5Gclose, where + " has no group 'generator/state_space'.");
    const std::string at = where + "/generator/state_space";
    doe::StateSpaceTruth& t = f.truth;
    t.present = IntAttribute(ss.get(), "used", at) != 0;
    t.alone = t.present && components == "state_space";
    t.generator_input = StringAttribute(ss.get(), "input", at);
    if (t.present) {
      t.tav = NumberAttribute(ss.get(), "tav", at);
      t.A = Matrix(ss.get(), "A", at, 0);
      t.B = Matrix(ss.get(), "B", at, 0);
      t.C = Matrix(ss.get(), "C", at, 0);
      t.K = Matrix(ss.get(), "K", at, 0);
      t.innovation_cov = Matrix(ss.get(), "innovation_covariance", at, 0);
      doe::SetMinimumPhaseTruth(t);
    }
    return f;
  } catch (const ReadError& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace vodoe::results
