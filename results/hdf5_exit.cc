#include "results/hdf5_exit.h"

#include <hdf5.h>

namespace vodoe::results {

void DisableHdf5ExitCleanup() { H5dont_atexit(); }

}  // namespace vodoe::results
