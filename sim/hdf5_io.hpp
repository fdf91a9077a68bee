// HDF5 primitives shared by the run-file writer (sim/h5md_writer.cpp) and reader
// (analysis/run_file.cpp). They return HDF5 status; each caller words its own errors, naming
// what it was writing or which file it was reading.
#pragma once
#include <hdf5.h>

#include <string>
#include <vector>

namespace granseg::h5 {

// H5Fopen without HDF5's own error stack printout, for a file that may not be whole: the caller
// names the file in its own message. The printout is restored afterwards.
inline hid_t open_file_quietly(const std::string& path, unsigned flags) {
  H5E_auto2_t print = nullptr;
  void* print_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &print, &print_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, print, print_data);
  return file;
}

inline hid_t open_or_create_group(hid_t parent, const std::string& name) {
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0) return H5Gopen2(parent, name.c_str(), H5P_DEFAULT);
  return H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

// A scalar string attribute, replacing one of the same name.
inline herr_t write_string_attribute(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name) > 0) H5Adelete(obj, name);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = a < 0 ? -1 : H5Awrite(a, type, value.c_str());
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  return status;
}

// The name granseg's files give their checksum in /parameters/checksums: every dataset with a
// value carries HDF5's Fletcher-32 filter, which HDF5 checks on every read of a chunk.
inline constexpr const char* kChecksumKind = "fletcher32";

// A creation property list for a dataset chunked as `chunk`, with the Fletcher-32 checksum last
// (over the stored bytes); `compressed` puts HDF5's byte shuffle and deflate at level 1 before it.
inline hid_t checksummed_layout(int rank, const hsize_t* chunk, bool compressed = false) {
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, rank, chunk);
  if (compressed) {
    H5Pset_shuffle(plist);
    H5Pset_deflate(plist, 1);
  }
  H5Pset_fletcher32(plist);
  return plist;
}

// A fixed-size dataset of `dims` (one dimension of values.size() if empty), replacing one of
// the same name; one checksummed chunk unless it is empty.
template <class T>
herr_t write_dataset(hid_t parent, const char* name, hid_t type, const std::vector<T>& values,
                     std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {values.size()};
  if (H5Lexists(parent, name, H5P_DEFAULT) > 0) H5Ldelete(parent, name, H5P_DEFAULT);
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t plist = values.empty() ? H5P_DEFAULT : checksummed_layout(static_cast<int>(dims.size()), dims.data());
  hid_t d = H5Dcreate2(parent, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  if (plist != H5P_DEFAULT) H5Pclose(plist);
  const herr_t status =
      d < 0 ? -1 : (values.empty() ? 0 : H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()));
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
  return status;
}

enum class ReadStatus { kOk, kMissing, kFailed };

// Every value of dataset `name` (a path relative to `parent`), flattened.
template <class T>
ReadStatus read_dataset(hid_t parent, const std::string& name, hid_t type, std::vector<T>* out) {
  hid_t d = H5Dopen2(parent, name.c_str(), H5P_DEFAULT);
  if (d < 0) return ReadStatus::kMissing;
  hid_t space = H5Dget_space(d);
  out->assign(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)), T{});
  const herr_t status = out->empty() ? 0 : H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data());
  H5Sclose(space);
  H5Dclose(d);
  return status < 0 ? ReadStatus::kFailed : ReadStatus::kOk;
}

// A scalar string attribute.
inline ReadStatus read_string_attribute(hid_t obj, const char* name, std::string* out) {
  if (H5Aexists(obj, name) <= 0) return ReadStatus::kMissing;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t type = a < 0 ? -1 : H5Aget_type(a);
  herr_t status = -1;
  if (type >= 0 && H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type)) {
    std::string value(H5Tget_size(type), '\0');
    status = H5Aread(a, type, value.data());
    *out = value.substr(0, value.find('\0'));  // the whole if there is no terminator
  }
  if (type >= 0) H5Tclose(type);
  if (a >= 0) H5Aclose(a);
  return status < 0 ? ReadStatus::kFailed : ReadStatus::kOk;
}

// A scalar numeric attribute, converted to `type`.
template <class T>
ReadStatus read_scalar_attribute(hid_t obj, const char* name, hid_t type, T* out) {
  if (H5Aexists(obj, name) <= 0) return ReadStatus::kMissing;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return ReadStatus::kFailed;
  hid_t space = H5Aget_space(a);
  const bool scalar = H5Sget_simple_extent_npoints(space) == 1;
  H5Sclose(space);
  const herr_t status = scalar ? H5Aread(a, type, out) : -1;
  H5Aclose(a);
  return status < 0 ? ReadStatus::kFailed : ReadStatus::kOk;
}

}  // namespace granseg::h5
