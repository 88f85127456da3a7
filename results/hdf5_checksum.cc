#include "results/hdf5_checksum.h"

#include <algorithm>
#include <cstring>

namespace vodoe::results {

hid_t ChecksummedDatasetCreation(hid_t file_type, const std::vector<hsize_t>& dims) {
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (dcpl < 0) return dcpl;
  hsize_t count = dims.empty() ? 0 : 1;
  for (hsize_t d : dims) count *= d;
  const bool variable = H5Tis_variable_str(file_type) > 0 || H5Tget_class(file_type) == H5T_VLEN;
  const std::size_t element = H5Tget_size(file_type);
  if (count == 0 || variable || element == 0) return dcpl;
  // Whole rows (every later dimension complete), as many as fit in a chunk, at least one; the
  // rows shared evenly between the chunks, since HDF5 stores the last chunk at full size too.
  std::vector<hsize_t> chunk = dims;
  hsize_t row_bytes = element;
  for (std::size_t k = 1; k < dims.size(); ++k) row_bytes *= dims[k];
  const hsize_t rows_per_chunk = std::clamp<hsize_t>(kChecksumChunkBytes / row_bytes, 1, dims[0]);
  const hsize_t chunks = (dims[0] + rows_per_chunk - 1) / rows_per_chunk;
  chunk[0] = (dims[0] + chunks - 1) / chunks;
  if (H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()) < 0 || H5Pset_fletcher32(dcpl) < 0) {
    H5Pclose(dcpl);
    return -1;
  }
  return dcpl;
}

hid_t ChecksummedFileAccess() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return fapl;
  if (H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110) < 0) {
    H5Pclose(fapl);
    return -1;
  }
  return fapl;
}

namespace {

herr_t FindChecksumError(unsigned /*n*/, const H5E_error2_t* error, void* found) {
  if (error->desc != nullptr && (std::strstr(error->desc, "Fletcher32") != nullptr ||
                                 std::strstr(error->desc, "checksum") != nullptr)) {
    *static_cast<bool*>(found) = true;
  }
  return 0;
}

}  // namespace

bool Hdf5ChecksumFailed() {
  bool found = false;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, FindChecksumError, &found);
  return found;
}

std::string ChecksumFailureText(const std::string& dataset) {
  return "fails the checksum of '" + dataset +
         "': its bytes changed after vodoe wrote them (a damaged disk or copy?); nothing from it is used. Restore a "
         "copy or write it again.";
}

}  // namespace vodoe::results
