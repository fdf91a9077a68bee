#include "sim/checkpoint_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "sim/granseg_version.hpp"
#include "sim/hdf5_write.hpp"
#include "sim/neighbours.hpp"
#include "sim/run_file_layout.hpp"

namespace granseg {

using namespace h5;

namespace {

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

// Every restored value, checked against the scene before the engine trusts it: a damaged value
// (a flipped byte, an edit) must stop the resume, not run on into a file marked complete.
void check_restored_values(const Scene& scene, const Checkpoint& cp, const PartReader& read) {
  const ParticleState& s = cp.state;
  const std::size_t n = s.size();
  const double h = 0.5 * scene.timing.t_minupdate;
  // Windows are a power of two times h; 2^40 h is past any run the cost bounds allow.
  if (cp.window_span < 1 || cp.window_span > (std::int64_t(1) << 40) || (cp.window_span & (cp.window_span - 1)))
    read.fail("checkpoint/window_span", "is " + std::to_string(cp.window_span) + ", not a power of two up to 2^40");
  const double t = static_cast<double>(cp.window) * h;
  const double run_end = scene.timing.duration + static_cast<double>(cp.window_span) * h;
  if (!(t <= run_end))
    read.fail("checkpoint/window", "puts the run at t = " + std::to_string(t) + " s, past its end (timing.duration = " +
                                       std::to_string(scene.timing.duration) + " s)");
  const double frames_by_then = t / scene.timing.t_takedata + 1;
  if (std::abs(static_cast<double>(cp.next_frame) - frames_by_then) > 2)
    read.fail("checkpoint/next_frame", "is " + std::to_string(cp.next_frame) + ", but " +
                                           std::to_string(static_cast<long long>(frames_by_then)) +
                                           " frames fall before t = " + std::to_string(t) + " s");
  std::array<int, kSpeciesCount> count{};
  for (std::size_t i = 0; i < n; ++i) {
    if (s.species[i] >= kSpeciesCount)
      read.fail("checkpoint/species", "holds " + std::to_string(s.species[i]) + " at particle " + std::to_string(i) +
                                          " (allowed 0 = c, 1 = p)");
    ++count[s.species[i]];
  }
  for (int sp = 0; sp < kSpeciesCount; ++sp)
    if (count[sp] != scene.species[sp].count)
      read.fail("checkpoint/species", "holds " + std::to_string(count[sp]) + " " + species_name(sp) + "'s, the scene " +
                                          std::to_string(scene.species[sp].count));
  const struct {
    const char* name;
    const std::vector<double>& values;
  } columns[] = {{"x", s.x},         {"y", s.y},         {"vx", s.vx},        {"vy", s.vy},
                 {"t_pos", s.t_pos}, {"t_vel", s.t_vel}, {"t_coll", s.t_coll}};
  for (const auto& column : columns)
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(column.values[i]))
        read.fail(std::string("checkpoint/") + column.name,
                  "holds a non-finite value at particle " + std::to_string(i));
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& [name, clock] : {std::pair<const char*, double>{"t_pos", s.t_pos[i]}, {"t_vel", s.t_vel[i]}})
      if (!(clock >= 0 && clock <= t))
        read.fail(std::string("checkpoint/") + name, "holds " + std::to_string(clock) + " s at particle " +
                                                         std::to_string(i) + ", outside the run so far [0, " +
                                                         std::to_string(t) + "] s");
  // Centres at the checkpoint's time, inside the box (the end walls move by their amplitude).
  std::vector<double> x(n), y(n);
  const double reach_x = scene.tray.end_walls_move ? scene.tray.end_wall_amplitude : 0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = s.x[i] + s.vx[i] * (t - s.t_pos[i]);
    y[i] = s.y[i] + s.vy[i] * (t - s.t_pos[i]);
    if (!(x[i] >= -reach_x && x[i] <= scene.box.length_x + reach_x && y[i] >= 0 && y[i] <= scene.box.length_y))
      read.fail("checkpoint/x", "and y put particle " + std::to_string(i) + " at (" + std::to_string(x[i]) + ", " +
                                    std::to_string(y[i]) + ") m at t = " + std::to_string(t) + " s, outside the box");
  }
  // No two disks overlap by more than round-off (the engine keeps contacts to 1e-12 m): the
  // Verlet list with a negative skin lists exactly the pairs that overlap by more.
  constexpr double kOverlapAllowed = 1e-9;  // m: a thousand times the engine's round-off
  const std::vector<double> radius = {scene.species[kC].radius, scene.species[kP].radius};
  VerletList overlapping;
  overlapping.build(x, y, s.species, {scene.box.length_x, scene.box.length_y, &radius}, -kOverlapAllowed);
  overlapping.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
    const double gap = std::hypot(x[i] - x[j], y[i] - y[j]) - radius[s.species[i]] - radius[s.species[j]];
    read.fail("checkpoint/x", "and y overlap particles " + std::to_string(i) + " and " + std::to_string(j) + " by " +
                                  std::to_string(-gap) + " m");
  });
}

}  // namespace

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
  check_restored_values(scene, *cp, read);
  return stored_scene;
}

// Cuts every time series of the open .part back to the rows before the checkpoint's next frame
// (the resumed run records the rest again). Every series is read and checked before any is cut,
// so that a damaged one stops the resume with the file as it was, not part-way through.
void cut_series_back(hid_t file, const std::string& part, long long next_frame) {
  std::vector<std::string> groups = {run_layout::kPosition, run_layout::kVelocity};
  if (H5Lexists(file, run_layout::kObservables + 1, H5P_DEFAULT) > 0) {
    hid_t obs = H5Gopen2(file, run_layout::kObservables, H5P_DEFAULT);
    H5Literate(
        obs, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr,
        [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
          static_cast<std::vector<std::string>*>(data)->push_back(run_layout::observable(name));
          return 0;
        },
        &groups);
    H5Gclose(obs);
  }
  struct Cut {
    std::string group;
    hsize_t keep;
  };
  std::vector<Cut> cuts;
  const PartReader read{part};
  for (const auto& grp : groups) {
    if (H5Lexists(file, grp.substr(0, grp.find('/', 1)).c_str(), H5P_DEFAULT) <= 0) continue;
    if (H5Lexists(file, grp.c_str(), H5P_DEFAULT) <= 0) continue;
    // Series may be sparser than the frames (positions every position_every frames), so
    // keep the rows whose step precedes the checkpoint's next frame.
    const auto steps = read.dataset_of<long long>(file, grp + "/step", H5T_NATIVE_LLONG, 0, "");
    for (const char* name : {"time", "value"})
      if (H5Lexists(file, (grp + "/" + name).c_str(), H5P_DEFAULT) <= 0) read.fail(grp + "/" + name, "is missing");
    cuts.push_back({grp, static_cast<hsize_t>(std::count_if(steps.begin(), steps.end(),
                                                            [&](long long st) { return st < next_frame; }))});
  }
  for (const Cut& cut : cuts)
    for (const char* name : {"step", "time", "value"}) {
      const std::string p = cut.group + "/" + name;
      hid_t d = H5Dopen2(file, p.c_str(), H5P_DEFAULT);
      hid_t space = H5Dget_space(d);
      hsize_t dims[3] = {0, 0, 0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      dims[0] = cut.keep;
      check(H5Dset_extent(d, dims), "truncating a time series for resume");
      H5Dclose(d);
    }
}

}  // namespace granseg
