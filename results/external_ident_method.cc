#include "results/external_ident_method.h"

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "doe/child_process.h"
#include "results/dataset_units.h"
#include "results/hdf5_handle.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct InputError : std::runtime_error {
  explicit InputError(const std::string& what) : std::runtime_error("HDF5 could not " + what) {}
};
using Handle = Hdf5Handle<InputError>;

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw InputError(what);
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

// A list of strings as one attribute (not a dataset: Octave's `load` of an HDF5 file stops at a
// string dataset, and ignores attributes).
void AttrStrings(hid_t obj, const char* name, const std::vector<std::string>& values) {
  Handle type = StringType();
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace for the attribute '" + std::string(name) + "'");
  Handle a(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           std::string("create the attribute '") + name + "'");
  std::vector<const char*> p;
  for (const std::string& v : values) p.push_back(v.c_str());
  if (n > 0) Check(H5Awrite(a.get(), type.get(), p.data()), std::string("write the attribute '") + name + "'");
}

void AttrNumber(hid_t obj, const char* name, double v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           std::string("create the attribute '") + name + "'");
  Check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &v), std::string("write the attribute '") + name + "'");
}

// The writer of one input file: every dataset gets its units (and frame) from the one schema.
class InputWriter {
 public:
  InputWriter(hid_t file, const doe::IdentificationSeries& s) : file_(file), series_(s) {
    for (const doe::IdentificationLevel& l : s.levels) level_units_.push_back(l.unit);
  }
  // rank 0: a scalar, 1: a vector of rows values, 2: rows × cols from a row-major buffer.
  void Numbers(const std::string& name, int rank, const double* data, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    Handle space(rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr), H5Sclose,
                 "create a dataspace for '" + name + "'");
    Handle set(H5Dcreate2(file_, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose, "create the dataset '" + name + "'");
    Units(set.get(), name);
    if (rank == 0 || rows * (rank == 2 ? cols : 1) > 0) {
      Check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write '" + name + "'");
    }
  }
  void Matrix(const std::string& name, const Eigen::MatrixXd& m) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
    Numbers(name, 2, rm.data(), static_cast<hsize_t>(rm.rows()), static_cast<hsize_t>(rm.cols()));
  }
 private:
  void Units(hid_t set, const std::string& name) {
    const std::optional<DatasetUnits> u = IdentInputDatasetUnits(name, series_.u_units, series_.y_units, level_units_);
    if (!u) throw std::logic_error("the identification input dataset '" + name + "' has no units in results/dataset_units.cc");
    AttrString(set, "units", u->units);
    if (!u->frame.empty()) AttrString(set, "frame", u->frame);
  }
  hid_t file_;
  const doe::IdentificationSeries& series_;
  std::vector<std::string> level_units_;
};

// A matrix of the answer: an array of rows of numbers (a bare number is 1 × 1).
Eigen::MatrixXd MatrixOf(const json& answer, const char* key, bool required) {
  if (!answer.contains(key)) {
    if (required) throw std::runtime_error(std::string("the answer has no \"") + key + "\"");
    return {};
  }
  const json& v = answer.at(key);
  if (v.is_number()) return Eigen::MatrixXd::Constant(1, 1, v.get<double>());
  if (!v.is_array()) throw std::runtime_error(std::string("\"") + key + "\" is not an array of rows");
  if (v.empty()) return {};
  const bool rows_are_arrays = v.front().is_array();
  const std::size_t cols = rows_are_arrays ? v.front().size() : 1;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& row = v[i];
    if (rows_are_arrays != row.is_array() || (rows_are_arrays && row.size() != cols)) {
      throw std::runtime_error(std::string("\"") + key + "\" row " + std::to_string(i) +
                               " does not have the length of row 0 (" + std::to_string(cols) + ")");
    }
    for (std::size_t j = 0; j < cols; ++j) {
      const json& x = rows_are_arrays ? row[j] : row;
      // JSON has no NaN; "nan", "inf" (as vodoe's journal writes them) are read so that the size
      // and finiteness checks name the value.
      if (x.is_string()) {
        const std::string t = x.get<std::string>();
        if (t == "nan" || t == "NaN") {
          m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = std::nan("");
          continue;
        }
        if (t == "inf" || t == "-inf" || t == "Infinity" || t == "-Infinity") {
          m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = t[0] == '-' ? -HUGE_VAL : HUGE_VAL;
          continue;
        }
      }
      if (!x.is_number()) {
        throw std::runtime_error(std::string("\"") + key + "\" holds " + x.dump() + " at row " + std::to_string(i) +
                                 ", column " + std::to_string(j) + "; expected a number");
      }
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = x.get<double>();
    }
  }
  return m;
}

Eigen::VectorXd VectorOf(const json& answer, const char* key) {
  const Eigen::MatrixXd m = MatrixOf(answer, key, false);
  if (m.size() == 0) return {};
  if (m.cols() != 1 && m.rows() != 1) {
    throw std::runtime_error(std::string("\"") + key + "\" is " + std::to_string(m.rows()) + " x " +
                             std::to_string(m.cols()) + "; expected a list of numbers");
  }
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

// The last non-empty line of a log, shortened: what a one-line failure note can carry.
std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  if (last.size() > 200) last = last.substr(0, 197) + "...";
  return last;
}

std::string Substitute(const std::string& arg, const std::map<std::string, std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < arg.size();) {
    bool replaced = false;
    if (arg[i] == '{') {
      for (const auto& [key, value] : values) {
        if (arg.compare(i, key.size(), key) == 0) {
          out += value;
          i += key.size();
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += arg[i++];
  }
  return out;
}

class ExternalCommandMethod : public doe::IdentificationMethod {
 public:
  ExternalCommandMethod(doe::IdentMethodSpec spec, std::string work_dir, bool own_dir)
      : spec_(std::move(spec)), work_dir_(std::move(work_dir)), own_dir_(own_dir) {
    // HDF5_USE_FILE_LOCKING=FALSE: the reader need not lock a file nobody else writes.
    for (const char* name : {"OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"}) {
      if (std::getenv(name) == nullptr) environment_.emplace_back(name, "1");
    }
    if (std::getenv("HDF5_USE_FILE_LOCKING") == nullptr) environment_.emplace_back("HDF5_USE_FILE_LOCKING", "FALSE");
  }
  ~ExternalCommandMethod() override {
    // A temporary folder of our own goes when it holds nothing (no failed flight's files).
    std::error_code ec;
    if (own_dir_ && fs::is_empty(work_dir_, ec)) fs::remove(work_dir_, ec);
  }

  doe::IdentifiedModel Identify(const doe::IdentificationSeries& s) const override {
    const std::string kept = work_dir_ + "/" + (s.flight.empty() ? std::string("flight") : s.flight) + "." +
                             spec_.name + "." + s.input;
    // The command runs in a folder of this process's own, renamed to `kept` when it fails: a
    // command left running by a killed vodoe cannot write into the folder of the resumed run.
    const std::string dir = kept + ".running-" + std::to_string(::getpid());
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (!fs::create_directories(dir, ec) && ec) {
      throw std::runtime_error("cannot create the folder " + dir + ": " + ec.message());
    }
    const std::string in = dir + "/in.h5", out = dir + "/out.json";
    const auto failed = [&](const std::string& why) {
      std::error_code e;
      fs::remove_all(kept, e);
      fs::rename(dir, kept, e);
      return std::runtime_error(why + " (files kept in " + (e ? dir : kept) + ")");
    };
    try {
      // No child may be spawned while the file is open: it would inherit the descriptor and the
      // HDF5 lock with it (doe::ChildSpawnMutex).
      const std::lock_guard<std::mutex> no_spawn(doe::ChildSpawnMutex());
      WriteIdentificationInput(in, s, spec_.name);
    } catch (const std::exception& e) {
      throw failed(std::string("the input file could not be written: ") + e.what());
    }
    const std::map<std::string, std::string> values = {
        {"{in}", in}, {"{out}", out}, {"{dir}", dir}, {"{order}", std::to_string(s.order)}};
    doe::ChildProcessOptions run;
    for (const std::string& a : spec_.command) run.argv.push_back(Substitute(a, values));
    run.stdout_path = dir + "/stdout.txt";
    run.stderr_path = dir + "/stderr.txt";
    run.timeout_seconds = spec_.timeout;
    run.environment = environment_;
    const doe::ChildProcessResult r = doe::RunChildProcess(run);
    if (r.end != doe::ChildProcessEnd::kExited || r.exit_status != 0) {
      std::string why = "the command " + r.Describe();
      const std::string last = LastLine(run.stderr_path);
      if (!last.empty()) why += "; its stderr ends: " + last;
      throw failed(why);
    }
    doe::IdentifiedModel model;
    try {
      model = ReadIdentificationAnswer(out);
      doe::CheckIdentifiedModel(model, s.u.cols(), s.y.cols(), s.order, s.feedthrough);
    } catch (const std::exception& e) {
      throw failed(e.what());
    }
    fs::remove_all(dir, ec);
    return model;
  }

 private:
  doe::IdentMethodSpec spec_;
  std::string work_dir_;
  bool own_dir_;
  std::vector<std::pair<std::string, std::string>> environment_;
};

}  // namespace

void WriteIdentificationInput(const std::string& path, const doe::IdentificationSeries& s, const std::string& method) {
  try {
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create " + path);
    InputWriter w(file.get(), s);
    w.Matrix("u", s.u);
    w.Matrix("y", s.y);
    Eigen::VectorXd t(s.u.rows());
    for (Eigen::Index k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) / s.rate_hz;
    w.Numbers("t", 1, t.data(), static_cast<hsize_t>(t.size()), 0);
    w.Matrix("true_position", s.reference);
    w.Numbers("rate", 0, &s.rate_hz, 0, 0);
    const double order = s.order;
    w.Numbers("order", 0, &order, 0, 0);
    std::vector<double> values;
    std::vector<std::string> names, units, labels;
    for (const doe::IdentificationLevel& l : s.levels) {
      values.push_back(l.value);
      names.push_back(l.factor);
      units.push_back(l.unit);
      labels.push_back(l.label);
    }
    w.Numbers("level_values", 1, values.data(), values.size(), 0);
    AttrStrings(file.get(), "level_names", names);
    AttrStrings(file.get(), "level_units", units);
    AttrStrings(file.get(), "level_labels", labels);
    AttrString(file.get(), "format", "vodoe-ident-input");
    AttrNumber(file.get(), "version", 1);
    AttrString(file.get(), "flight", s.flight);
    AttrString(file.get(), "input", s.input);
    AttrString(file.get(), "method", method);
    AttrNumber(file.get(), "rate", s.rate_hz);
    AttrNumber(file.get(), "order", s.order);
    AttrNumber(file.get(), "block_rows", s.block_rows);
    AttrNumber(file.get(), "feedthrough", s.feedthrough ? 1 : 0);
    Handle u(H5Dopen2(file.get(), "u", H5P_DEFAULT), H5Dclose, "open 'u'");
    AttrString(u.get(), "name", s.input);
    Check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), "flush " + path);
  } catch (const InputError& e) {
    throw std::runtime_error(std::string(e.what()) + " (" + path + ")");
  }
}

doe::IdentifiedModel ReadIdentificationAnswer(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("the command wrote no answer " + path);
  std::stringstream text;
  text << in.rdbuf();
  const json answer = ParseAnswerJson(text.str(), "the answer " + path);
  if (!answer.is_object()) throw std::runtime_error("the answer " + path + " is not a JSON object");
  if (answer.contains("error")) throw std::runtime_error("the method reports: " + AnswerError(answer));
  return AnswerModel(answer);
}

nlohmann::json ParseAnswerJson(const std::string& text, const std::string& what) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::string hint = text.find("NaN") != std::string::npos || text.find("Infinity") != std::string::npos
                                 ? " (NaN and Infinity, which Python's json writes, are not JSON)"
                                 : "";
    throw std::runtime_error(what + " is not JSON: " + e.what() + hint);
  }
}

std::string AnswerError(const nlohmann::json& answer) {
  const json& e = answer.at("error");
  return e.is_string() ? e.get<std::string>() : e.dump();
}

doe::IdentifiedModel AnswerModel(const nlohmann::json& answer) {
  doe::IdentifiedModel m;
  m.A = MatrixOf(answer, "A", true);
  m.B = MatrixOf(answer, "B", true);
  m.C = MatrixOf(answer, "C", true);
  m.D = MatrixOf(answer, "D", false);
  m.K = MatrixOf(answer, "K", true);
  m.innovation_cov = MatrixOf(answer, "innovation_cov", true);
  m.predictor_x0 = VectorOf(answer, "x0");
  m.singular_values = VectorOf(answer, "singular_values");
  return m;
}

std::unique_ptr<doe::IdentificationMethod> MakeExternalCommandMethod(const doe::IdentMethodSpec& spec,
                                                                     const doe::IdentificationContext& context) {
  if (!spec.external()) throw std::invalid_argument("The method '" + spec.name + "' has no command to run.");
  std::string dir = context.work_dir;
  const bool own = dir.empty();
  if (own) {
    std::string pattern = (fs::temp_directory_path() / "vodoe-ident-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder for the external method " + spec.name);
    }
    dir = pattern;
  } else {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create the folder " + dir + " for the external method " + spec.name + ": " + ec.message());
    dir = fs::absolute(dir).string();
  }
  return std::make_unique<ExternalCommandMethod>(spec, dir, own);
}

void EnableExternalCommandMethods() { doe::SetExternalCommandMethodFactory(MakeExternalCommandMethod); }

}  // namespace vodoe::results
