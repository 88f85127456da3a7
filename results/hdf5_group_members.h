// The names of the links of an HDF5 group, in name order — the order the writers' names sort in
// (campaign, flight and table names are zero-padded or fixed), for the readers of the results and
// flight files that walk a group's members.
//
//   for (const std::string& name : Hdf5GroupMembers(group.get())) { … }
#pragma once

#include <string>
#include <vector>

#include <hdf5.h>

namespace vodoe::results {

inline std::vector<std::string> Hdf5GroupMembers(hid_t group) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names);
  return names;
}

}  // namespace vodoe::results
