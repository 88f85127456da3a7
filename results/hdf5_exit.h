// Turns off HDF5's exit cleanup (H5_term_library, which HDF5 registers with atexit and which
// closes every file still open). Why: a file whose flush failed on a full disk can never be
// closed — HDF5 1.10's metadata cache is left inconsistent ("slist already enabled?") — and the
// cleanup's second attempt to close it crashes the process after its error line. vodoe closes
// every HDF5 object it opens itself (Hdf5Handle), so the cleanup has nothing else to do. (For the
// same reason vodoe links HDF5's C library only: the C++ wrapper calls H5close at exit itself.)
//
//   int main() { vodoe::results::DisableHdf5ExitCleanup(); ... }   // before any other HDF5 call
#pragma once

namespace vodoe::results {

void DisableHdf5ExitCleanup();

}  // namespace vodoe::results
