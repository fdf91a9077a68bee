#include "sim/h5md_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sim/granseg_version.hpp"
#include "sim/hdf5_io.hpp"
#include "sim/pressure.hpp"
#include "sim/storage.hpp"

namespace granseg {
namespace {

void check(herr_t status, const char* what) {
  if (status < 0) throw std::runtime_error(std::string("HDF5 error while ") + what);
}

hid_t make_group(hid_t parent, const std::string& name) { return h5::open_or_create_group(parent, name); }

void attr_string(hid_t obj, const char* name, const std::string& value) {
  check(h5::write_string_attribute(obj, name, value), "writing a string attribute");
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
  check(h5::write_dataset(parent, name, type, values, std::move(dims)), "writing a dataset");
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

// What `resume` reads from a .part, each failure worded with the file and the item's path.
struct PartReader {
  std::string part;
  [[noreturn]] void fail(const std::string& item, const std::string& why) const {
    throw std::runtime_error("cannot resume from " + part + ": " + item + " " + why +
                             "; run without --resume to start afresh");
  }
  // Dataset `name` of `parent` (the checkpoint group unless `within` says otherwise), of `size`
  // values unless 0.
  template <class T>
  std::vector<T> dataset_of(hid_t parent, const std::string& name, hid_t type, std::size_t size,
                            const char* within = "checkpoint/") const {
    std::vector<T> out;
    const h5::ReadStatus status = h5::read_dataset(parent, name, type, &out);
    const std::string item = within + name;
    if (status == h5::ReadStatus::kMissing) fail(item, "is missing");
    if (status != h5::ReadStatus::kOk) fail(item, "cannot be read");
    if (size != 0 && out.size() != size)
      fail(item, "holds " + std::to_string(out.size()) + " values, not " + std::to_string(size));
    return out;
  }
  long long attribute_of(hid_t g, const char* name, long long lowest) const {
    long long value = 0;
    const h5::ReadStatus status = h5::read_scalar_attribute(g, name, H5T_NATIVE_LLONG, &value);
    const std::string item = std::string("checkpoint/") + name;
    if (status == h5::ReadStatus::kMissing) fail(item, "is missing");
    if (status != h5::ReadStatus::kOk) fail(item, "cannot be read as one integer");
    if (value < lowest) fail(item, "is " + std::to_string(value) + ", below " + std::to_string(lowest));
    return value;
  }
};

// Appends one row to an extendible dataset whose first dimension is time.
void append_row(hid_t d, const void* row, hid_t type) {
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

}  // namespace

H5mdWriter::H5mdWriter(const std::string& path, const Scene& scene, const ParticleState& initial,
                       const std::string& insitu_measures)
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
  hid_t author = make_group(h5md, "author");
  attr_string(author, "name", "granseg user");
  hid_t creator = make_group(h5md, "creator");
  attr_string(creator, "name", "granseg");
  attr_string(creator, "version", GRANSEG_VERSION);
  H5Gclose(creator);
  H5Gclose(author);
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

  hid_t params = make_group(file_, "parameters");
  attr_string(params, "scene", scene_text_);
  attr_string(params, "scene_file", scene.source);
  attr_string(params, "insitu_measures", insitu_measures);
  attr_array<unsigned long long>(params, "seed", H5T_NATIVE_ULLONG, {static_cast<unsigned long long>(scene.seed)});
  attr_string(params, "program_version", GRANSEG_VERSION);
  attr_array<int>(params, "model_version", H5T_NATIVE_INT, {GRANSEG_MODEL_VERSION});
  attr_array<double>(params, "compacity", H5T_NATIVE_DOUBLE, {scene.compacity()});
  attr_array<int>(params, "complete", H5T_NATIVE_INT, {0});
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
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, rank, chunk);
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
  const std::string group = "/observables/" + name;
  H5Gclose(make_group(file_, "observables"));
  H5Gclose(make_group(file_, group));
  append_element(group, step, time);
  append_row(series(group, "value", H5T_NATIVE_DOUBLE, 0), &value, H5T_NATIVE_DOUBLE);
}

// Room asked for before each write: everything since the last flush (HDF5 may still hold it in
// memory) and this frame, twice over (a chunk and its index entry), and a margin for metadata.
constexpr std::uintmax_t kRoomMargin = 256u << 10;  // bytes

void H5mdWriter::on_frame(const Frame& f) {
  const bool positions = f.index % position_every_ == 0;
  unflushed_ += (positions ? 4 * n_ * sizeof(double) : 0) + 32 * 2 * sizeof(double);  // vectors, ~30 scalar series
  ensure_room(part_path(path_), 2 * unflushed_ + kRoomMargin);
  auto vec_element = [&](const std::string& name, const std::vector<double>& a, const std::vector<double>& b) {
    const std::string group = "/particles/all/" + name;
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

namespace {

// The checkpoint's own file: the scene and model it belongs to, and /checkpoint.
void write_checkpoint_file(const std::string& file_path, const std::string& scene_text, const Checkpoint& cp) {
  const hid_t f = H5Fcreate(file_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot create " + file_path);
  FileHandle closes{f};  // on an error
  hid_t params = make_group(f, "parameters");
  attr_string(params, "scene", scene_text);
  attr_array<int>(params, "model_version", H5T_NATIVE_INT, {GRANSEG_MODEL_VERSION});
  H5Gclose(params);
  hid_t g = make_group(f, "checkpoint");
  const ParticleState& s = cp.state;
  dataset<double>(g, "x", H5T_NATIVE_DOUBLE, s.x);
  dataset<double>(g, "y", H5T_NATIVE_DOUBLE, s.y);
  dataset<double>(g, "vx", H5T_NATIVE_DOUBLE, s.vx);
  dataset<double>(g, "vy", H5T_NATIVE_DOUBLE, s.vy);
  dataset<double>(g, "t_pos", H5T_NATIVE_DOUBLE, s.t_pos);
  dataset<double>(g, "t_vel", H5T_NATIVE_DOUBLE, s.t_vel);
  dataset<double>(g, "t_coll", H5T_NATIVE_DOUBLE, s.t_coll);
  dataset<std::uint32_t>(g, "counter", H5T_NATIVE_UINT32, s.counter);
  dataset<std::uint8_t>(g, "species", H5T_NATIVE_UINT8, s.species);
  dataset<unsigned char>(g, "rng_state", H5T_NATIVE_UCHAR, cp.rng_state);
  const Observables& o = cp.observables;
  std::vector<std::uint64_t> counts(o.collisions.begin(), o.collisions.end());
  counts.insert(counts.end(), {o.events, o.windows, o.rebuilds});
  dataset<std::uint64_t>(g, "counts", H5T_NATIVE_UINT64, counts);
  std::vector<double> sums = {o.virial,          o.wall_impulse[0], o.wall_impulse[1],
                              o.wall_impulse[2], o.wall_impulse[3], o.since};
  dataset<double>(g, "accumulators", H5T_NATIVE_DOUBLE, sums);
  attr_array<long long>(g, "window", H5T_NATIVE_LLONG, {static_cast<long long>(cp.window)});
  attr_array<long long>(g, "window_span", H5T_NATIVE_LLONG, {static_cast<long long>(cp.window_span)});
  attr_array<long long>(g, "next_frame", H5T_NATIVE_LLONG, {static_cast<long long>(cp.next_frame)});
  H5Gclose(g);
  closes.id = -1;
  check(H5Fclose(f), "closing a checkpoint file");
}

}  // namespace

// The checkpoint had been rewritten in place inside the .part, array by array: a kill during the
// write left positions of one time beside velocities and clocks of another, and a resume from it
// went its own way (1 of 19 kills, with a checkpoint every 0.01 s). Now the frames reach the disk
// first, and the checkpoint is written whole under a temporary name and renamed over the last,
// which POSIX makes atomic: a kill at any moment leaves the last checkpoint or the new one.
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

namespace {

// The scene a run file or checkpoint file was written for, after checking that this program's
// model wrote it.
std::string stored_scene_of(hid_t file, const PartReader& read) {
  if (H5Lexists(file, "parameters", H5P_DEFAULT) <= 0) read.fail("parameters", "is missing");
  std::string scene_text;
  int model_version = 0;
  const GroupHandle params{H5Gopen2(file, "parameters", H5P_DEFAULT)};
  if (h5::read_string_attribute(params.id, "scene", &scene_text) != h5::ReadStatus::kOk)
    read.fail("parameters/scene", "is missing or unreadable");
  if (h5::read_scalar_attribute(params.id, "model_version", H5T_NATIVE_INT, &model_version) != h5::ReadStatus::kOk ||
      model_version != GRANSEG_MODEL_VERSION)
    read.fail("parameters/model_version",
              "is not this program's model version " + std::to_string(GRANSEG_MODEL_VERSION));
  return scene_text;
}

// Reads the checkpoint file of a .part, both opened read-only, after checking that they continue
// the same run: nothing in either file changes unless all of it is sound. Returns the .part's
// scene text.
std::string read_checkpoint(const std::string& part, const std::string& checkpoint_file, const Scene& scene,
                            const std::string& insitu_measures, Checkpoint* cp) {
  // Checked first, so that the common mistakes get a plain answer and no HDF5 error stack.
  if (!std::filesystem::exists(part)) {
    const std::string done = part.substr(0, part.size() - std::string(".part").size());
    throw std::runtime_error("cannot resume: there is no " + part +
                             (std::filesystem::exists(done) ? " (" + done + " is complete: that run has finished)"
                                                            : " (no run to this file was started)"));
  }
  const hid_t part_file = h5::open_file_quietly(part, H5F_ACC_RDONLY);
  if (part_file < 0)
    throw std::runtime_error("cannot resume: " + part +
                             " is not a readable HDF5 file (cut short by a kill while it "
                             "was written?): run afresh, without --resume");
  const FileHandle closes_part{part_file};
  const PartReader part_read{part};
  // The .part must continue the same run: the same scene (seed and duration included, as the
  // command line gives them) and the same model, else the result would be neither run.
  const std::string stored_scene = stored_scene_of(part_file, part_read);
  if (scene_settings(stored_scene) != scene_settings(scene_to_toml(scene)))
    part_read.fail("parameters/scene",
                   "differs from " + scene.source + " with the options given (another scene, seed or duration)");
  // The in-situ series must go on as they began (written before these were recorded: none).
  std::string stored_measures;
  const GroupHandle params{H5Gopen2(part_file, "parameters", H5P_DEFAULT)};
  if (h5::read_string_attribute(params.id, "insitu_measures", &stored_measures) == h5::ReadStatus::kFailed)
    part_read.fail("parameters/insitu_measures", "cannot be read");
  if (stored_measures != insitu_measures)
    part_read.fail("parameters/insitu_measures", "is '" + stored_measures + "', but this command measures '" +
                                                     insitu_measures + "' (give the killed run's --measure)");
  if (!std::filesystem::exists(checkpoint_file)) {
    if (H5Lexists(part_file, "checkpoint", H5P_DEFAULT) > 0)
      throw std::runtime_error("cannot resume: " + part +
                               " holds its checkpoint inside, as granseg wrote them up to "
                               "program version 0.1.0 (docs/output.md); this one resumes only from " +
                               checkpoint_file + ": run afresh");
    throw std::runtime_error("cannot resume: " + part + " has no checkpoint yet (no " + checkpoint_file +
                             ": the run died before its first)");
  }
  const PartReader read{checkpoint_file};
  const hid_t file = h5::open_file_quietly(checkpoint_file, H5F_ACC_RDONLY);
  if (file < 0)
    throw std::runtime_error("cannot resume: " + checkpoint_file +
                             " is not a readable HDF5 file: run afresh, without --resume");
  const FileHandle closes{file};
  // Written by the run that wrote the .part (a fresh run removes an old checkpoint first).
  if (stored_scene_of(file, read) != stored_scene) read.fail("parameters/scene", "differs from " + part + "'s");
  if (H5Lexists(file, "checkpoint", H5P_DEFAULT) <= 0) read.fail("checkpoint", "is missing");
  const GroupHandle checkpoint{H5Gopen2(file, "checkpoint", H5P_DEFAULT)};
  const hid_t g = checkpoint.id;
  const std::size_t n = static_cast<std::size_t>(scene.particle_count());
  ParticleState& s = cp->state;
  s.x = read.dataset_of<double>(g, "x", H5T_NATIVE_DOUBLE, n);
  s.y = read.dataset_of<double>(g, "y", H5T_NATIVE_DOUBLE, n);
  s.vx = read.dataset_of<double>(g, "vx", H5T_NATIVE_DOUBLE, n);
  s.vy = read.dataset_of<double>(g, "vy", H5T_NATIVE_DOUBLE, n);
  s.t_pos = read.dataset_of<double>(g, "t_pos", H5T_NATIVE_DOUBLE, n);
  s.t_vel = read.dataset_of<double>(g, "t_vel", H5T_NATIVE_DOUBLE, n);
  s.t_coll = read.dataset_of<double>(g, "t_coll", H5T_NATIVE_DOUBLE, n);
  s.counter = read.dataset_of<std::uint32_t>(g, "counter", H5T_NATIVE_UINT32, n);
  s.species = read.dataset_of<std::uint8_t>(g, "species", H5T_NATIVE_UINT8, n);
  cp->rng_state = read.dataset_of<unsigned char>(g, "rng_state", H5T_NATIVE_UCHAR, 0);
  const auto counts = read.dataset_of<std::uint64_t>(g, "counts", H5T_NATIVE_UINT64, kCollisionKinds + 3);
  const auto sums = read.dataset_of<double>(g, "accumulators", H5T_NATIVE_DOUBLE, 6);
  Observables& o = cp->observables;
  for (int k = 0; k < kCollisionKinds; ++k) o.collisions[k] = counts[k];
  o.events = counts[kCollisionKinds];
  o.windows = counts[kCollisionKinds + 1];
  o.rebuilds = counts[kCollisionKinds + 2];
  o.virial = sums[0];
  for (int k = 0; k < 4; ++k) o.wall_impulse[k] = sums[1 + k];
  o.since = sums[5];
  cp->window = read.attribute_of(g, "window", 0);
  cp->next_frame = read.attribute_of(g, "next_frame", 0);
  // Written since adaptive windows (model version 4); 1 is what earlier checkpoints meant.
  cp->window_span = H5Aexists(g, "window_span") > 0 ? read.attribute_of(g, "window_span", 1) : 1;
  return stored_scene;
}

}  // namespace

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
  // Drop frames recorded after the checkpoint: the resumed run records them again.
  std::vector<std::string> groups = {"/particles/all/position", "/particles/all/velocity"};
  if (H5Lexists(w.file_, "observables", H5P_DEFAULT) > 0) {
    hid_t obs = H5Gopen2(w.file_, "observables", H5P_DEFAULT);
    H5Literate(
        obs, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr,
        [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
          static_cast<std::vector<std::string>*>(data)->push_back(std::string("/observables/") + name);
          return 0;
        },
        &groups);
    H5Gclose(obs);
  }
  // Every series is read and checked before any is cut, so that a damaged one stops the resume
  // with the file as it was, not part-way through.
  struct Cut {
    std::string group;
    hsize_t keep;
  };
  std::vector<Cut> cuts;
  const PartReader read{part};
  for (const auto& grp : groups) {
    if (H5Lexists(w.file_, grp.substr(0, grp.find('/', 1)).c_str(), H5P_DEFAULT) <= 0) continue;
    if (H5Lexists(w.file_, grp.c_str(), H5P_DEFAULT) <= 0) continue;
    // Series may be sparser than the frames (positions every position_every frames), so
    // keep the rows whose step precedes the checkpoint's next frame.
    const auto steps = read.dataset_of<long long>(w.file_, grp + "/step", H5T_NATIVE_LLONG, 0, "");
    for (const char* name : {"time", "value"})
      if (H5Lexists(w.file_, (grp + "/" + name).c_str(), H5P_DEFAULT) <= 0) read.fail(grp + "/" + name, "is missing");
    cuts.push_back({grp, static_cast<hsize_t>(std::count_if(steps.begin(), steps.end(),
                                                            [&](long long st) { return st < next_frame; }))});
  }
  for (const Cut& cut : cuts)
    for (const char* name : {"step", "time", "value"}) {
      const std::string p = cut.group + "/" + name;
      hid_t d = H5Dopen2(w.file_, p.c_str(), H5P_DEFAULT);
      hid_t space = H5Dget_space(d);
      hsize_t dims[3] = {0, 0, 0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      dims[0] = cut.keep;
      check(H5Dset_extent(d, dims), "truncating a time series for resume");
      H5Dclose(d);
    }
  return w;
}

void H5mdWriter::finish(double wall_seconds) {
  hid_t params = H5Gopen2(file_, "parameters", H5P_DEFAULT);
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
