// An owned HDF5 identifier — file, group, dataset, dataspace, type or attribute of the C API —
// closed when it goes out of scope, for the flight files and the campaign results file. The C
// API reports failure by a negative identifier; the constructor turns that into Error(what), so
// every call site says what it was doing and nothing leaks on the way out.
//
//   using Handle = Hdf5Handle<CampaignFileError>;
//   Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path + ": cannot open");
#pragma once

#include <string>

#include <hdf5.h>

namespace vodoe::results {

template <typename Error>
class Hdf5Handle {
 public:
  Hdf5Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw Error(what);
  }
  ~Hdf5Handle() {
    if (id_ >= 0) close_(id_);
  }
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  Hdf5Handle(Hdf5Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Hdf5Handle& operator=(Hdf5Handle&&) = delete;
  hid_t get() const { return id_; }
  // Gives up ownership (for a close whose result the caller checks).
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

}  // namespace vodoe::results
