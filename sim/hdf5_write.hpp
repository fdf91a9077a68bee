// HDF5 writing helpers shared by the run file's writer (h5md_writer.cpp) and its checkpoint
// file (checkpoint_file.cpp): each throws std::runtime_error naming what it was writing.
#pragma once
#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/hdf5_io.hpp"

namespace granseg::h5 {

inline void check(herr_t status, const char* what) {
  if (status < 0) throw std::runtime_error(std::string("HDF5 error while ") + what);
}

inline hid_t make_group(hid_t parent, const std::string& name) { return open_or_create_group(parent, name); }

inline void attr_string(hid_t obj, const char* name, const std::string& value) {
  check(write_string_attribute(obj, name, value), "writing a string attribute");
}

template <class T>
void attr_array(hid_t obj, const char* name, hid_t type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  if (H5Aexists(obj, name) > 0) H5Adelete(obj, name);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, type, values.data()), "writing an attribute");
  H5Aclose(a);
  H5Sclose(space);
}

template <class T>
void dataset(hid_t parent, const char* name, hid_t type, const std::vector<T>& values, std::vector<hsize_t> dims = {}) {
  check(write_dataset(parent, name, type, values, std::move(dims)), "writing a dataset");
}

// Closes an HDF5 object however the reading that needs it ends.
template <herr_t (*Close)(hid_t)>
struct Handle {
  explicit Handle(hid_t object) : id(object) {}
  hid_t id;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0) Close(id);
  }
};
using FileHandle = Handle<H5Fclose>;
using GroupHandle = Handle<H5Gclose>;

// Appends one row to an extendible dataset whose first dimension is time.
inline void append_row(hid_t d, const void* row, hid_t type) {
  hid_t space = H5Dget_space(d);
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  hsize_t grown[3] = {dims[0] + 1, dims[1], dims[2]};
  check(H5Dset_extent(d, grown), "extending a time series");
  space = H5Dget_space(d);
  hsize_t start[3] = {dims[0], 0, 0}, count[3] = {1, dims[1], dims[2]};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t mem = H5Screate_simple(rank, count, nullptr);
  check(H5Dwrite(d, type, mem, space, H5P_DEFAULT, row), "appending a time series row");
  H5Sclose(mem);
  H5Sclose(space);
}

}  // namespace granseg::h5
