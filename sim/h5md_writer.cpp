#include "sim/h5md_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sim/checkpoint_file.hpp"
#include "sim/granseg_version.hpp"
#include "sim/hdf5_write.hpp"
#include "sim/pressure.hpp"
#include "sim/run_file_layout.hpp"
#include "sim/storage.hpp"

namespace granseg {

using namespace h5;

H5mdWriter::H5mdWriter(const std::string& path, const Scene& scene, const ParticleState& initial,
                       const std::string& insitu_measures, const std::string& author)
    : path_(path),
      scene_text_(scene_to_toml(scene)),
      scene_(scene),
      n_(initial.size()),
      position_every_(scene.timing.position_every) {
  const std::string part = part_path(path);
  remove_unfinished(path);
  file_ = H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error("cannot create " + part);
  hid_t h5md = make_group(file_, "h5md");
  attr_array<int>(h5md, "version", H5T_NATIVE_INT, {1, 1});
  hid_t author_group = make_group(h5md, "author");
  attr_string(author_group, "name", author);
  hid_t creator = make_group(h5md, "creator");
  attr_string(creator, "name", "granseg");
  attr_string(creator, "version", GRANSEG_VERSION);
  H5Gclose(creator);
  H5Gclose(author_group);
  H5Gclose(h5md);

  hid_t particles = make_group(file_, "particles");
  hid_t all = make_group(particles, "all");
  hid_t box = make_group(all, "box");
  attr_array<int>(box, "dimension", H5T_NATIVE_INT, {2});
  {  // boundary = ["none", "none"]: the box has walls
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 5);
    const hsize_t two = 2;
    hid_t space = H5Screate_simple(1, &two, nullptr);
    hid_t a = H5Acreate2(box, "boundary", type, space, H5P_DEFAULT, H5P_DEFAULT);
    const char values[2][5] = {{'n', 'o', 'n', 'e', 0}, {'n', 'o', 'n', 'e', 0}};
    H5Awrite(a, type, values);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }
  dataset<double>(box, "edges", H5T_NATIVE_DOUBLE, {scene.box.length_x, scene.box.length_y});
  std::vector<int> species(initial.species.begin(), initial.species.end());
  std::vector<double> radius(n_), mass(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    radius[i] = scene.species[initial.species[i]].radius;
    mass[i] = scene.species[initial.species[i]].mass;
  }
  // Time-independent H5MD elements are plain datasets; radius and mass are our additions.
  dataset<int>(all, "species", H5T_NATIVE_INT, species);
  dataset<double>(all, "radius", H5T_NATIVE_DOUBLE, radius);
  dataset<double>(all, "mass", H5T_NATIVE_DOUBLE, mass);
  H5Gclose(box);
  H5Gclose(all);
  H5Gclose(particles);

  hid_t params = make_group(file_, run_layout::kParameters);
  attr_string(params, "scene", scene_text_);
  attr_string(params, "scene_file", scene.source);
  attr_string(params, "insitu_measures", insitu_measures);
  attr_array<unsigned long long>(params, "seed", H5T_NATIVE_ULLONG, {static_cast<unsigned long long>(scene.seed)});
  attr_string(params, "program_version", GRANSEG_VERSION);
  attr_array<int>(params, "model_version", H5T_NATIVE_INT, {GRANSEG_MODEL_VERSION});
  attr_array<double>(params, "compacity", H5T_NATIVE_DOUBLE, {scene.compacity()});
  attr_array<int>(params, "complete", H5T_NATIVE_INT, {0});
  attr_string(params, "checksums", kChecksumKind);
  H5Gclose(params);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

H5mdWriter::H5mdWriter(H5mdWriter&& o) noexcept
    : path_(std::move(o.path_)),
      scene_text_(std::move(o.scene_text_)),
      scene_(std::move(o.scene_)),
      file_(o.file_),
      n_(o.n_),
      position_every_(o.position_every_),
      open_(std::move(o.open_)) {
  o.file_ = -1;
  o.open_.clear();
}

H5mdWriter::~H5mdWriter() {
  for (auto& [k, d] : open_) H5Dclose(d);
  if (file_ >= 0) H5Fclose(file_);
}

// An H5MD time-dependent element: group with step, time and value, grown one row a frame.
hid_t H5mdWriter::series(const std::string& group, const std::string& name, hid_t type, int columns) {
  const std::string key = group + "/" + name;
  if (auto it = open_.find(key); it != open_.end()) return it->second;
  hid_t g = H5Gopen2(file_, group.c_str(), H5P_DEFAULT);
  hid_t d;
  if (H5Lexists(g, name.c_str(), H5P_DEFAULT) > 0) {
    d = H5Dopen2(g, name.c_str(), H5P_DEFAULT);
  } else {
    const int rank = columns == 2 ? 3 : 1;  // per-particle 2D vectors, or one scalar a frame
    hsize_t dims[3] = {0, n_, 2}, maxd[3] = {H5S_UNLIMITED, n_, 2}, chunk[3] = {1, n_, 2};
    if (rank == 1) { chunk[0] = 256; }
    hid_t space = H5Screate_simple(rank, dims, maxd);
    // Positions and velocities, shuffled and deflated: full-entropy doubles, 12 % smaller for
    // 1.3 CPU s per 70 MB (docs/output.md); the scalar series are too small to matter.
    hid_t plist = checksummed_layout(rank, chunk, columns == 2);
    d = H5Dcreate2(g, name.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    H5Pclose(plist);
    H5Sclose(space);
  }
  H5Gclose(g);
  if (d < 0) throw std::runtime_error("cannot create dataset " + key);
  open_[key] = d;
  return d;
}

void H5mdWriter::append_element(const std::string& group, std::int64_t step, double time) {
  const long long st = step;
  append_row(series(group, "step", H5T_NATIVE_LLONG, 0), &st, H5T_NATIVE_LLONG);
  append_row(series(group, "time", H5T_NATIVE_DOUBLE, 0), &time, H5T_NATIVE_DOUBLE);
}

void H5mdWriter::write_observable(const std::string& name, std::int64_t step, double time, double value) {
  const std::string group = run_layout::observable(name);
  H5Gclose(make_group(file_, run_layout::kObservables));
  H5Gclose(make_group(file_, group));
  append_element(group, step, time);
  append_row(series(group, "value", H5T_NATIVE_DOUBLE, 0), &value, H5T_NATIVE_DOUBLE);
}

// Room asked for before each write: everything since the last flush (HDF5 may still hold it in
// memory) and this frame, twice over (a chunk and its index entry), and a margin for metadata.
constexpr std::uintmax_t kRoomMargin = 256u << 10;  // bytes

// The scalar series on_frame writes: kinetic energies (x, y per species), the virial and four wall
// pressures, the collision counts per kind, the events.
constexpr int kFrameScalarSeries = 2 * kSpeciesCount + 1 + 4 + kCollisionKinds + 1;

double H5mdWriter::estimated_bytes(const Scene& scene, int insitu_series) {
  const double frames = std::floor(scene.timing.duration / scene.timing.t_takedata) + 1;
  const double vector_frames = std::ceil(frames / scene.timing.position_every);
  const double step_and_time = sizeof(long long) + sizeof(double);
  const double vectors = 2 * (step_and_time + 2.0 * scene.particle_count() * sizeof(double));  // position, velocity
  const double scalars = (kFrameScalarSeries + insitu_series) * (step_and_time + sizeof(double));
  return vector_frames * vectors + frames * scalars;
}

void H5mdWriter::on_frame(const Frame& f) {
  const bool positions = f.index % position_every_ == 0;
  unflushed_ += (positions ? 4 * n_ * sizeof(double) : 0) + 32 * 2 * sizeof(double);  // vectors, ~30 scalar series
  ensure_room(part_path(path_), 2 * unflushed_ + kRoomMargin);
  auto vec_element = [&](const std::string& name, const std::vector<double>& a, const std::vector<double>& b) {
    const std::string group = std::string(run_layout::kParticles) + "/" + name;
    H5Gclose(make_group(file_, group));
    append_element(group, f.index, f.time);
    std::vector<double> row(2 * n_);
    for (std::size_t i = 0; i < n_; ++i) {
      row[2 * i] = a[i];
      row[2 * i + 1] = b[i];
    }
    append_row(series(group, "value", H5T_NATIVE_DOUBLE, 2), row.data(), H5T_NATIVE_DOUBLE);
  };
  if (positions) {
    vec_element("position", *f.x, *f.y);
    vec_element("velocity", *f.vx, *f.vy);
  }
  auto scalar = [&](const std::string& name, double value) { write_observable(name, f.index, f.time, value); };
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    scalar(std::string("kinetic_energy_") + species_name(sp) + "_x", f.kinetic_energy[sp][0]);
    scalar(std::string("kinetic_energy_") + species_name(sp) + "_y", f.kinetic_energy[sp][1]);
  }
  const Pressures pressures = frame_pressures(f, scene_);
  scalar("virial_pressure", pressures.virial);
  static const char* walls[4] = {"left", "right", "bottom", "top"};
  for (int w = 0; w < 4; ++w) scalar(std::string("wall_pressure_") + walls[w], pressures.wall[w]);
  for (int k = 0; k < kCollisionKinds; ++k)
    scalar(std::string("collisions_") + collision_kind_name(k), static_cast<double>(f.totals->collisions[k]));
  scalar("events", static_cast<double>(f.totals->events));
}

void H5mdWriter::remove_unfinished(const std::string& path) {
  for (const std::string& p : {part_path(path), checkpoint_path(path), checkpoint_path(path) + ".tmp"})
    std::filesystem::remove(p);
}

// The frames reach the disk first, and the checkpoint is written whole under a temporary name
// and renamed over the last, which POSIX makes atomic: a kill at any moment leaves the last
// checkpoint or the new one, each consistent with the frames before it.
void H5mdWriter::write_checkpoint(const Checkpoint& cp) {
  ensure_room(part_path(path_), 2 * unflushed_ + kRoomMargin);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the frames before a checkpoint");
  unflushed_ = 0;
  const std::string temporary = checkpoint_path(path_) + ".tmp";
  // The checkpoint holds each particle's state and the random stream: a few hundred bytes each.
  ensure_room(temporary, 512 * n_ + kRoomMargin);
  write_checkpoint_file(temporary, scene_text_, cp);
  std::filesystem::rename(temporary, checkpoint_path(path_));
}

H5mdWriter H5mdWriter::resume(const std::string& path, const Scene& scene, Checkpoint* cp,
                              const std::string& insitu_measures) {
  const std::string part = part_path(path);
  const std::string scene_text = read_checkpoint(part, checkpoint_path(path), scene, insitu_measures, cp);
  const ParticleState& s = cp->state;
  const long long next_frame = cp->next_frame;
  H5mdWriter w;
  w.path_ = path;
  w.scene_text_ = scene_text;
  w.position_every_ = scene.timing.position_every;
  w.scene_ = scene;
  w.file_ = H5Fopen(part.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (w.file_ < 0) throw std::runtime_error("cannot resume: " + part + " cannot be opened for writing");
  w.n_ = s.size();
  cut_series_back(w.file_, part, next_frame);
  return w;
}

void H5mdWriter::finish(double wall_seconds) {
  hid_t params = H5Gopen2(file_, run_layout::kParameters, H5P_DEFAULT);
  attr_array<double>(params, "wall_seconds", H5T_NATIVE_DOUBLE, {wall_seconds});
  attr_array<int>(params, "complete", H5T_NATIVE_INT, {1});
  H5Gclose(params);
  for (auto& [k, d] : open_) H5Dclose(d);
  open_.clear();
  check(H5Fclose(file_), "closing the run file");
  file_ = -1;
  std::filesystem::rename(part_path(path_), path_);
  // Only now: a kill before the rename leaves a .part that can still be resumed.
  remove_unfinished(path_);
}

}  // namespace granseg
