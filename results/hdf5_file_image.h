// An HDF5 file built in memory and written to disk in one plain write(2): the way vodoe writes
// its flight files, so that a full disk or an I/O error is a failed write that the caller
// reports in one line, never a failure inside HDF5's own flush. (The campaign results file is
// streamed to disk instead, since it grows with the campaigns: results/campaign_store.h, with
// results/hdf5_exit.h for the failed flush.)
//
//   Handle file(CreateInMemoryHdf5(), H5Fclose, "cannot create the file in memory");
//   ... H5Gcreate2 / H5Dwrite into file.get() ...
//   const std::string error = WriteHdf5Image(file.get(), "out/results.h5.partial");
//   if (!error.empty()) throw ...;                 // e.g. "No space left on device"
//
// Why: with the default (sec2) driver a full disk makes H5Fflush and then H5Fclose fail, and
// HDF5 1.10 keeps a file whose close failed in its table of open files; at exit, its cleanup
// (H5_term_library, registered with atexit) closes it again, flushes into the same full disk,
// and crashes — the segmentation fault after the right error line of issue 14. A core-driver
// file without backing store never touches the disk, so its close cannot fail that way.
// Cost: the whole file is held in memory once.
#pragma once

#include <string>

#include <hdf5.h>

namespace vodoe::results {

// A new, empty HDF5 file in memory (core driver, 4 MiB growth steps, no backing store); a
// negative id on failure, as H5Fcreate.
hid_t CreateInMemoryHdf5();

// Flushes the in-memory file `file` and writes its image to `path` (created with O_EXCL and
// O_NOFOLLOW — the caller clears the way with PreparePartialPath, results/atomic_file.h —,
// written, fsync'd and closed, every step checked); "" on success, else the system's reason
// ("No space left on device") or what HDF5 could not do. On failure `path` may hold a part of
// the image: the caller removes it.
std::string WriteHdf5Image(hid_t file, const std::string& path);

}  // namespace vodoe::results
