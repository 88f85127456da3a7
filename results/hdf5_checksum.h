// Fletcher32 checksums on the datasets vodoe writes, so that a byte changed on disk after the
// write (a flipped bit, a bad copy, an edit) is found when the file is read instead of passing
// into a report or export as a wrong number. HDF5 applies filters to chunked datasets only: each
// non-empty numeric dataset is stored in chunks of at most kChecksumChunkBytes along its first
// dimension (whole rows), each chunk with its own checksum, which HDF5 verifies on every read
// (H5Pset_edc_check's default) and reports as a failed H5Dread.
//
//   const hid_t dcpl = ChecksummedDatasetCreation(file_type, dims);   // owned: H5Pclose it
//   H5Dcreate2(parent, name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
//   if (H5Dread(...) < 0 && Hdf5ChecksumFailed()) ... "fails its checksum" ...
//
// The campaign results file is written in HDF5 1.10's file format (ChecksummedFileAccess),
// whose metadata — superblock, object headers with their attributes, chunk indexes — carries
// checksums too, and whose single-chunk and fixed-array chunk indexes cost no B-tree node per
// dataset (in the earliest format a chunked dataset costs a 3 kB B-tree node: a 4-flight results
// file grew from 127 to 541 kB; in 1.10's it is 119 kB). Reading it needs HDF5 1.10 or later
// (2016: h5py, Debian 10 and later, MATLAB releases built on HDF5 1.10). The files built in
// memory (flight files, sweep summaries: results/hdf5_file_image.h) keep the earliest format,
// checksummed datasets only. Files written before (contiguous datasets without the filter)
// read as they always did.
// Variable-length strings are left contiguous: their checksum would cover only the references
// into HDF5's global heap, not the text (the heap itself has no checksum).
#pragma once

#include <string>
#include <vector>

#include <hdf5.h>

namespace vodoe::results {

// A chunk's largest size: small enough that rewriting the chunk a batch of rows ends in costs
// little (the campaign file is written batch by batch, each batch closing its datasets), large
// enough that the per-chunk index entry and 4-byte checksum are under 1 % of the data.
constexpr hsize_t kChecksumChunkBytes = 16 * 1024;

// A dataset-creation property list (the caller closes it) for a dataset of `file_type` and
// shape `dims`: chunked with Fletcher32 when the dataset holds values of a fixed-size type, a
// plain copy of the default list otherwise (empty or scalar shape, variable-length type).
// Negative on failure, as the HDF5 calls.
hid_t ChecksummedDatasetCreation(hid_t file_type, const std::vector<hsize_t>& dims);

// A file-access property list (the caller closes it) that writes HDF5 1.10's file format, with
// checksummed metadata (see above); negative on failure.
hid_t ChecksummedFileAccess();

// True when the HDF5 call that just failed (the error stack of this thread, before any other
// HDF5 call clears it) failed because a Fletcher32 checksum did not match the data.
bool Hdf5ChecksumFailed();

// The end of a message on a file whose dataset failed its checksum, after "The campaign file
// 'P' ": "fails the checksum of 'DATASET': …".
std::string ChecksumFailureText(const std::string& dataset);

}  // namespace vodoe::results
