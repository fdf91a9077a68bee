#include "analysis/run_file.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "sim/hdf5_io.hpp"
#include "sim/hdf5_write.hpp"
#include "sim/run_file_layout.hpp"

namespace granseg::analysis {
namespace {

// Our messages name the file and the path; HDF5's own error stack printout adds noise.
void silence_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

template <class T>
std::vector<T> read_all(hid_t file, const std::string& file_path, const std::string& name, hid_t type) {
  std::vector<T> out;
  const h5::ReadStatus status = h5::read_dataset(file, name, type, &out);
  if (status == h5::ReadStatus::kMissing)
    throw RunFileError(file_path + ": no dataset " + name + " (not a granseg run file?)");
  if (status == h5::ReadStatus::kFailed) throw RunFileError(file_path + ": cannot read " + name);
  return out;
}

bool link_exists(hid_t file, const std::string& path) {
  // H5Lexists needs every intermediate group to exist; check them one by one.
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

}  // namespace

RunFile::RunFile(const std::string& path) : path_(path) {
  silence_hdf5();
  if (!std::filesystem::exists(path)) throw RunFileError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw RunFileError(path + ": not an HDF5 file");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw RunFileError(path + ": cannot open");
  try {
    for (const std::string& p :
         {std::string(run_layout::kBoxEdges), std::string(run_layout::kSpecies), std::string(run_layout::kRadius),
          std::string(run_layout::kMass), run_layout::value_of(run_layout::kPosition),
          run_layout::value_of(run_layout::kVelocity)})
      if (!link_exists(file_, p)) throw RunFileError(path + ": no " + p + " (not a granseg run file?)");
    const auto edges = read_all<double>(file_, path, run_layout::kBoxEdges, H5T_NATIVE_DOUBLE);
    if (edges.size() != 2) throw RunFileError(path + ": /particles/all/box/edges must hold [Lx, Ly]");
    box_ = {edges[0], edges[1]};
    const auto sp = read_all<int>(file_, path, run_layout::kSpecies, H5T_NATIVE_INT);
    const auto r = read_all<double>(file_, path, run_layout::kRadius, H5T_NATIVE_DOUBLE);
    const auto m = read_all<double>(file_, path, run_layout::kMass, H5T_NATIVE_DOUBLE);
    if (r.size() != sp.size() || m.size() != sp.size())
      throw RunFileError(path + ": species, radius and mass have different lengths");
    radius_ = mass_ = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    species_.resize(sp.size());
    for (std::size_t i = 0; i < sp.size(); ++i) {
      if (sp[i] != kC && sp[i] != kP)
        throw RunFileError(path + ": /particles/all/species[" + std::to_string(i) + "] = " + std::to_string(sp[i]) +
                           " (allowed 0 = c, 1 = p)");
      species_[i] = static_cast<std::uint8_t>(sp[i]);
      if (std::isnan(radius_[sp[i]])) {
        radius_[sp[i]] = r[i];
        mass_[sp[i]] = m[i];
      }
      if (r[i] != radius_[sp[i]] || m[i] != mass_[sp[i]])
        throw RunFileError(path + ": particles of species " + species_name(sp[i]) + " differ in radius or mass");
    }
    const auto steps = read_all<long long>(file_, path, run_layout::step_of(run_layout::kPosition), H5T_NATIVE_LLONG);
    steps_.assign(steps.begin(), steps.end());
    times_ = read_all<double>(file_, path, run_layout::time_of(run_layout::kPosition), H5T_NATIVE_DOUBLE);
    if (times_.size() != steps_.size()) throw RunFileError(path + ": position step and time differ in length");
    compacity_ = std::numeric_limits<double>::quiet_NaN();
    complete_ = false;
    if (link_exists(file_, run_layout::kParameters)) {
      hid_t g = H5Gopen2(file_, run_layout::kParameters, H5P_DEFAULT);
      // Both are optional (files of other programs); one that is there must read as one number.
      int complete = 0;
      const h5::ReadStatus compacity_status = h5::read_scalar_attribute(g, "compacity", H5T_NATIVE_DOUBLE, &compacity_);
      const h5::ReadStatus complete_status = h5::read_scalar_attribute(g, "complete", H5T_NATIVE_INT, &complete);
      const h5::ReadStatus version_status =
          h5::read_scalar_attribute(g, "model_version", H5T_NATIVE_INT, &model_version_);
      const h5::ReadStatus scene_status = h5::read_string_attribute(g, "scene", &scene_text_);
      if (h5::read_string_attribute(g, "insitu_measures", &insitu_measures_) != h5::ReadStatus::kOk)
        insitu_measures_.clear();
      if (h5::read_scalar_attribute(g, "wall_seconds", H5T_NATIVE_DOUBLE, &wall_seconds_) != h5::ReadStatus::kOk)
        wall_seconds_ = std::numeric_limits<double>::quiet_NaN();
      H5Gclose(g);
      if (version_status != h5::ReadStatus::kOk) model_version_ = 0;
      if (scene_status != h5::ReadStatus::kOk) scene_text_.clear();
      if (compacity_status == h5::ReadStatus::kFailed)
        throw RunFileError(path + ": /parameters compacity is not one number");
      if (complete_status == h5::ReadStatus::kFailed)
        throw RunFileError(path + ": /parameters complete is not one integer");
      if (compacity_status != h5::ReadStatus::kOk) compacity_ = std::numeric_limits<double>::quiet_NaN();
      complete_ = complete_status == h5::ReadStatus::kOk && complete == 1;
    }
  } catch (...) {
    H5Fclose(file_);
    throw;
  }
}

RunFile::~RunFile() {
  if (file_ >= 0) H5Fclose(file_);
}

void RunFile::read_vectors(const std::string& name, std::size_t k, std::vector<double>* a,
                           std::vector<double>* b) const {
  hid_t d = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw RunFileError(path_ + ": cannot open " + name);
  hid_t space = H5Dget_space(d);
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  const std::size_t n = species_.size();
  if (rank != 3 || dims[1] != n || dims[2] != 2 || k >= dims[0]) {
    H5Sclose(space);
    H5Dclose(d);
    throw RunFileError(path_ + ": " + name + " is not [frames][" + std::to_string(n) + "][2] with frame " +
                       std::to_string(k));
  }
  hsize_t start[3] = {k, 0, 0}, count[3] = {1, n, 2};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t mem = H5Screate_simple(3, count, nullptr);
  std::vector<double> row(2 * n);
  const herr_t st = H5Dread(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, row.data());
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  if (st < 0) throw RunFileError(path_ + ": cannot read frame " + std::to_string(k) + " of " + name);
  a->resize(n);
  b->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    (*a)[i] = row[2 * i];
    (*b)[i] = row[2 * i + 1];
  }
}

void RunFile::read_frame(std::size_t k, std::vector<double>* x, std::vector<double>* y, std::vector<double>* vx,
                         std::vector<double>* vy) const {
  read_vectors(run_layout::value_of(run_layout::kPosition), k, x, y);
  read_vectors(run_layout::value_of(run_layout::kVelocity), k, vx, vy);
}

RunFile::Series RunFile::read_series(const std::string& group) const {
  if (!link_exists(file_, group + "/value")) throw RunFileError(path_ + ": no time series " + group);
  Series s;
  const auto steps = read_all<long long>(file_, path_, group + "/step", H5T_NATIVE_LLONG);
  s.step.assign(steps.begin(), steps.end());
  s.time = read_all<double>(file_, path_, group + "/time", H5T_NATIVE_DOUBLE);
  s.value = read_all<double>(file_, path_, group + "/value", H5T_NATIVE_DOUBLE);
  return s;
}

namespace {

// Every dataset of the file, by path.
std::vector<std::string> dataset_paths(hid_t file) {
  std::vector<std::string> out;
  H5Ovisit2(
      file, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type != H5O_TYPE_DATASET) return 0;
        std::string path(1, '/');
        path.append(name);
        static_cast<std::vector<std::string>*>(data)->push_back(std::move(path));
        return 0;
      },
      &out, H5O_INFO_BASIC);
  return out;
}

// Reads dataset `name` a row (first index) at a time as doubles, handing each row to `row`;
// "" or why it could not (no checksum, a checksum that fails, a read error).
template <class Row>
std::string read_rows(hid_t file, const std::string& name, Row row) {
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) return name + " cannot be opened";
  const hid_t space = H5Dget_space(d);
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  const hid_t plist = H5Dget_create_plist(d);
  unsigned flags = 0;
  std::size_t values = 0;
  unsigned filter_info = 0;
  const bool checksummed =
      H5Pget_filter_by_id2(plist, H5Z_FILTER_FLETCHER32, &flags, &values, nullptr, 0, nullptr, &filter_info) >= 0;
  H5Pclose(plist);
  std::string why;
  const hssize_t points = H5Sget_simple_extent_npoints(space);
  if (rank < 1 || rank > 3) {
    why = name + " has rank " + std::to_string(rank);
  } else if (points > 0 && !checksummed) {
    why = name + " carries no checksum";
  } else if (points > 0) {
    hsize_t count[3] = {1, dims[1], dims[2]};
    const hsize_t per_row = static_cast<hsize_t>(points) / dims[0];
    std::vector<double> buffer(per_row);
    const hid_t mem = H5Screate_simple(rank, count, nullptr);
    for (hsize_t k = 0; k < dims[0] && why.empty(); ++k) {
      hsize_t start[3] = {k, 0, 0};
      H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
      if (H5Dread(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, buffer.data()) < 0)
        why = name + " row " + std::to_string(k) + " fails its checksum or cannot be read";
      else
        why = row(k, buffer);
    }
    H5Sclose(mem);
  }
  H5Sclose(space);
  H5Dclose(d);
  return why;
}

// Whether a dataset's group is the positions' or the velocities' (stored every position_every frames).
bool particle_series(const std::string& dataset) {
  const std::string group = dataset.substr(0, dataset.rfind('/'));
  return group == run_layout::kPosition || group == run_layout::kVelocity;
}

}  // namespace

std::string run_file_damage(const std::string& path) {
  try {
    const RunFile f(path);
    if (!f.complete()) return "the run is not complete (parameters/complete is not 1)";
    const Scene scene = parse_scene(f.scene_text(), path + " /parameters/scene");
    const hid_t file = h5::open_file_quietly(path, H5F_ACC_RDONLY);
    if (file < 0) return "it cannot be opened";
    const h5::FileHandle closes{file};
    std::string kind;
    const hid_t params = H5Gopen2(file, run_layout::kParameters, H5P_DEFAULT);
    const h5::ReadStatus status = h5::read_string_attribute(params, "checksums", &kind);
    H5Gclose(params);
    if (status != h5::ReadStatus::kOk || kind != h5::kChecksumKind)
      return "it was written without checksums (/parameters/checksums is not \"" + std::string(h5::kChecksumKind) +
             "\"; run files carry them from program version 0.8.0)";
    const Timing& timing = scene.timing;
    const double reach_x = scene.tray.end_walls_move ? scene.tray.end_wall_amplitude : 0;
    const std::string position = run_layout::value_of(run_layout::kPosition);
    const std::string velocity = run_layout::value_of(run_layout::kVelocity);
    std::map<std::string, hsize_t> rows;  // time-series dataset -> rows
    for (const std::string& name : dataset_paths(file)) {
      const bool analysis = name.starts_with("/analysis/");  // written afterwards, by granseg analyze
      const double stride = particle_series(name) ? timing.position_every : 1;
      hsize_t count = 0;
      const std::string why = read_rows(file, name, [&](hsize_t k, const std::vector<double>& row) -> std::string {
        count = k + 1;
        if (analysis) return "";
        const std::string at = name + " row " + std::to_string(k);
        if (name == position || name == velocity)
          for (std::size_t i = 0; i + 1 < row.size(); i += 2) {
            if (!std::isfinite(row[i]) || !std::isfinite(row[i + 1]))
              return at + " holds a non-finite value (particle " + std::to_string(i / 2) + ")";
            if (name == position && !(row[i] >= -reach_x && row[i] <= scene.box.length_x + reach_x && row[i + 1] >= 0 &&
                                      row[i + 1] <= scene.box.length_y))
              return at + " puts particle " + std::to_string(i / 2) + " outside the box";
          }
        if (name.ends_with("/step") && row.size() == 1 && row[0] != k * stride)
          return at + " is step " + std::to_string(row[0]) + ", not " + std::to_string(k * stride) + " (a gap)";
        if (name.ends_with("/time") && row.size() == 1 &&
            !(std::abs(row[0] - k * stride * timing.t_takedata) <= 1e-9 * (1 + row[0])))
          return at + " is t = " + std::to_string(row[0]) + " s, not step times t_takedata";
        return "";
      });
      if (!why.empty()) return why;
      if (!analysis && (name.ends_with("/step") || name.ends_with("/time") || name.ends_with("/value")))
        rows[name] = count;
    }
    // Every series as long as its step and time, and the frames reaching the run's end.
    const auto frames = static_cast<hsize_t>(std::floor(timing.duration / timing.t_takedata * (1 + 1e-12))) + 1;
    for (const auto& [name, n] : rows) {
      const hsize_t expected =
          particle_series(name) ? (frames + timing.position_every - 1) / timing.position_every : frames;
      if (n != expected)
        return name + " holds " + std::to_string(n) + " rows, not the " + std::to_string(expected) +
               " frames of a run of " + std::to_string(timing.duration) + " s (cut short?)";
    }
    if (!rows.count(run_layout::step_of(run_layout::kPosition))) return "it has no positions";
  } catch (const std::exception& e) { return std::string("it cannot be read as a run file (") + e.what() + ")"; }
  return "";
}

namespace {

template <class T>
void write_dataset(hid_t group, const char* name, hid_t type, const std::vector<T>& values, const std::string& where) {
  if (h5::write_dataset(group, name, type, values) < 0) throw RunFileError(where + ": cannot write " + name);
}

}  // namespace

AnalysisGroup time_series(const std::string& name, const std::vector<std::int64_t>& step,
                          const std::vector<double>& time, const std::vector<double>& value) {
  AnalysisGroup g;
  g.name = name;
  g.integers.emplace_back("step", step);
  g.reals.emplace_back("time", time);
  g.reals.emplace_back("value", value);
  return g;
}

namespace {

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& where) {
  if (h5::write_string_attribute(obj, name.c_str(), value) < 0)
    throw RunFileError(where + ": cannot write attribute " + name);
}

void fill_group(hid_t g, const AnalysisGroup& group, const std::string& where) {
  for (const auto& [name, values] : group.integers) {
    const std::vector<long long> v(values.begin(), values.end());
    write_dataset(g, name.c_str(), H5T_NATIVE_LLONG, v, where);
  }
  for (const auto& [name, values] : group.reals) write_dataset(g, name.c_str(), H5T_NATIVE_DOUBLE, values, where);
  for (const auto& [name, value] : group.attributes) write_string_attribute(g, name, value, where);
}

}  // namespace

void write_analysis(const std::string& path, const std::vector<AnalysisGroup>& groups) {
  silence_hdf5();
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) throw RunFileError(path + ": cannot open for writing the /analysis group");
  hid_t analysis = h5::open_or_create_group(file, "analysis");
  try {
    if (analysis < 0) throw RunFileError(path + ": cannot create /analysis");
    for (const auto& group : groups) {
      const std::string tmp = "." + group.name + ".tmp";
      if (H5Lexists(analysis, tmp.c_str(), H5P_DEFAULT) > 0) H5Ldelete(analysis, tmp.c_str(), H5P_DEFAULT);
      hid_t g = H5Gcreate2(analysis, tmp.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (g < 0) throw RunFileError(path + ": cannot create /analysis/" + tmp);
      try {
        fill_group(g, group, path);
      } catch (...) {
        H5Gclose(g);
        throw;
      }
      H5Gclose(g);
      if (H5Lexists(analysis, group.name.c_str(), H5P_DEFAULT) > 0)
        H5Ldelete(analysis, group.name.c_str(), H5P_DEFAULT);
      if (H5Lmove(analysis, tmp.c_str(), analysis, group.name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw RunFileError(path + ": cannot move /analysis/" + tmp + " to /analysis/" + group.name);
    }
  } catch (...) {
    if (analysis >= 0) H5Gclose(analysis);
    H5Fclose(file);
    throw;
  }
  H5Gclose(analysis);
  if (H5Fclose(file) < 0) throw RunFileError(path + ": error while closing after writing /analysis");
}

}  // namespace granseg::analysis
