// Speed against accuracy: each knob of the model's numerics swept alone from the paper's setting
// (docs/performance.md, "Speed against accuracy"), on the standard scene at C = 0.6043, several
// seeds per setting. Per run: the observables the figures are made of, after a relaxation:
//   - granular temperature m <v_a^2> of each species and axis (J);
//   - collision frequency per particle of each pair kind (cc, cp, pp; 1/s);
//   - each species' drive response: amplitude and phase of its mean x velocity at the drive
//     frequency (least squares on a + b sin(omega t) + c cos(omega t) over the frames);
// and its cost, CPU seconds per simulated second. Writes one table block per knob (mean over the
// seeds and its standard error; each observable also relative to the knob's finest setting)
// for figures/speed_accuracy.gp.
// usage: bench_speed_accuracy OUT.dat [--seeds N] [--duration S] [--jobs J] [--quick]
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Dense>

#include "analysis/tables.hpp"
#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;

namespace {

constexpr int kObservables =
    4 + 3 + 4;  // T (c x, c y, p x, p y), rates (cc, cp, pp), drive (amp c, phase c, amp p, phase p)
const char* kObservableNames[kObservables] = {"T_cx",          "T_cy",        "T_px",         "T_py",
                                              "rate_cc",       "rate_cp",     "rate_pp",      "drive_amp_c",
                                              "drive_phase_c", "drive_amp_p", "drive_phase_p"};

struct Setting {
  std::string knob;    // "interval", "first_order", "noiseless", "t_icolmin", "size", "per_species"
  double value = 0;    // t_minupdate / min tau, t_icolmin (s), area fraction of the tray
  bool paper = false;  // the paper's setting
};

Scene scene_for(const Setting& s, double duration) {
  double area = 1.0 / 16;
  if (s.knob == "size") area = s.value;
  const double scale = std::sqrt(area);
  Scene sc =
      testing::standard_scene(0.18 * scale, 0.09 * scale, static_cast<int>(std::lround(1600 * area)), 0, duration);
  sc.species[kP].count = static_cast<int>(std::lround(sc.p_count_for_compacity(0.6043)));
  const double tau_p = sc.species[kP].mass / sc.species[kP].damping;
  sc.timing.t_minupdate = 0.01 * tau_p;
  if (s.knob == "interval" || s.knob == "first_order" || s.knob == "noiseless") sc.timing.t_minupdate = s.value * tau_p;
  // Without noise the drive alone agitates the p's: whether the collision frequency's dependence
  // on the interval comes from the noise's kicks shows here.
  if (s.knob == "noiseless")
    for (auto& q : sc.species) q.noise_x = q.noise_y = 0;
  if (s.knob == "first_order") sc.timing.velocity_update = VelocityUpdate::kFirstOrder;
  if (s.knob == "t_icolmin") sc.timing.t_icolmin = s.value;
  if (s.knob == "per_species") sc.timing.per_species_interval = s.value != 0;
  return sc;
}

class Recorder final : public Observer {
 public:
  Recorder(double skip, double omega) : skip_(skip), omega_(omega) {}
  void on_frame(const Frame& f) override {
    if (f.time < skip_) return;
    if (!started_) {
      started_ = true;
      t0_ = f.time;
      for (int k = 0; k < 3; ++k) c0_[k] = f.totals->collisions[k];
    }
    t1_ = f.time;
    for (int k = 0; k < 3; ++k) c1_[k] = f.totals->collisions[k];
    for (int sp = 0; sp < 2; ++sp)
      for (int a = 0; a < 2; ++a)
        if (f.count[sp] > 0) ke_[sp][a] += 2 * f.kinetic_energy[sp][a] / f.count[sp];
    ++frames_;
    double sum[2] = {0, 0};
    for (std::size_t i = 0; i < f.vx->size(); ++i) sum[(*f.species)[i]] += (*f.vx)[i];
    std::array<double, 2> mean{};
    for (int sp = 0; sp < 2; ++sp) mean[sp] = f.count[sp] > 0 ? sum[sp] / f.count[sp] : 0;
    times_.push_back(f.time);
    mean_vx_.push_back(mean);
    count_ = f.count;
  }
  // Observables in kObservableNames' order.
  std::vector<double> result() const {
    std::vector<double> out;
    for (int sp = 0; sp < 2; ++sp)
      for (int a = 0; a < 2; ++a) out.push_back(ke_[sp][a] / frames_);
    const double span = t1_ - t0_, n = count_[0] + count_[1];
    for (int k = 0; k < 3; ++k) out.push_back(2.0 * static_cast<double>(c1_[k] - c0_[k]) / (span * n));
    for (int sp = 0; sp < 2; ++sp) {
      const auto [amplitude, phase] = drive_response(sp);
      out.push_back(amplitude);
      out.push_back(phase);
    }
    return out;
  }

 private:
  // Least squares of mean v_x on (1, sin, cos) (Eigen's QR): the amplitude and phase of the
  // sin and cos coefficients.
  std::pair<double, double> drive_response(int sp) const {
    Eigen::MatrixXd basis(static_cast<Eigen::Index>(times_.size()), 3);
    Eigen::VectorXd v(static_cast<Eigen::Index>(times_.size()));
    for (std::size_t k = 0; k < times_.size(); ++k) {
      const auto row = static_cast<Eigen::Index>(k);
      basis.row(row) << 1.0, std::sin(omega_ * times_[k]), std::cos(omega_ * times_[k]);
      v(row) = mean_vx_[k][sp];
    }
    const Eigen::Vector3d coef = basis.colPivHouseholderQr().solve(v);
    return {std::hypot(coef(1), coef(2)), std::atan2(coef(2), coef(1))};
  }
  double skip_, omega_;
  bool started_ = false;
  double t0_ = 0, t1_ = 0;
  std::uint64_t c0_[3] = {}, c1_[3] = {};
  double ke_[2][2] = {};
  long frames_ = 0;
  std::vector<double> times_;
  std::vector<std::array<double, 2>> mean_vx_;
  std::array<int, 2> count_{};
};

struct RunOutcome {
  std::vector<double> observables;  // empty if the run collapsed
  double cpu_per_sim_second = NAN;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

RunOutcome run_one(const Setting& setting, std::uint64_t seed, double duration, double skip) {
  Scene s = scene_for(setting, duration);
  s.seed = seed;
  Recorder recorder(skip, s.tray.angular_frequency());
  RunOutcome out;
  try {
    const ParticleState initial = make_initial_state(s);
    Engine engine(s, initial);
    engine.run_until(skip, recorder);
    const double start = thread_cpu_seconds();
    engine.run_until(duration, recorder);
    out.cpu_per_sim_second = (thread_cpu_seconds() - start) / (duration - skip);
    out.observables = recorder.result();
  } catch (const CollapseError&) { out.observables.clear(); }
  return out;
}

struct Summary {
  std::vector<double> mean, error;  // per observable, and the cost last
  int runs = 0, collapsed = 0;
};

// Mean and standard error over the seeds that ran through.
Summary summarise(const std::vector<RunOutcome>& runs) {
  Summary s;
  s.mean.assign(kObservables + 1, 0);
  s.error.assign(kObservables + 1, 0);
  std::vector<std::vector<double>> values;
  for (const auto& r : runs) {
    if (r.observables.empty()) {
      ++s.collapsed;
      continue;
    }
    std::vector<double> v = r.observables;
    v.push_back(r.cpu_per_sim_second);
    values.push_back(v);
  }
  s.runs = static_cast<int>(values.size());
  for (int k = 0; k <= kObservables; ++k) {
    double m = 0, v = 0;
    for (const auto& x : values) m += x[k] / values.size();
    for (const auto& x : values) v += (x[k] - m) * (x[k] - m) / (values.size() - 1);
    s.mean[k] = values.empty() ? NAN : m;
    s.error[k] = values.size() > 1 ? std::sqrt(v / values.size()) : NAN;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.dat [--seeds N] [--duration S] [--jobs J] [--quick]\n", argv[0]);
    return 2;
  }
  const std::string out_path = argv[1];
  int seeds = 6, jobs = 2;
  double duration = 10.0, skip = 2.0;
  bool quick = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc)
      seeds = std::atoi(argv[++i]);
    else if (a == "--duration" && i + 1 < argc)
      duration = std::atof(argv[++i]);
    else if (a == "--jobs" && i + 1 < argc)
      jobs = std::atoi(argv[++i]);
    else if (a == "--quick")
      quick = true;
    else {
      std::fprintf(stderr, "%s: unknown argument '%s'\n", argv[0], a.c_str());
      return 2;
    }
  }
  if (seeds < 2 || jobs < 1 || !(duration > skip)) {
    std::fprintf(stderr, "%s: need --seeds >= 2, --jobs >= 1, --duration > %g s\n", argv[0], skip);
    return 2;
  }
  // The finest setting of each knob comes first: the others are measured against it.
  std::vector<Setting> settings;
  const std::vector<double> intervals = quick ? std::vector<double>{0.0025, 0.01, 0.04}
                                              : std::vector<double>{0.0025, 0.005, 0.01, 0.02, 0.04, 0.08, 0.16, 0.32};
  for (double f : intervals) settings.push_back({"interval", f, f == 0.01});
  for (double f : quick ? std::vector<double>{0.01, 0.04} : std::vector<double>{0.0025, 0.01, 0.04, 0.16})
    settings.push_back({"first_order", f, false});
  for (double f : quick ? std::vector<double>{0.0025, 0.04} : std::vector<double>{0.0025, 0.01, 0.04, 0.16})
    settings.push_back({"noiseless", f, false});
  for (double t : quick ? std::vector<double>{1e-6, 5e-5} : std::vector<double>{1e-6, 1e-5, 5e-5, 2e-4, 1e-3})
    settings.push_back({"t_icolmin", t, t == 5e-5});
  for (double on : {0.0, 1.0}) settings.push_back({"per_species", on, on == 0});
  for (double a : quick ? std::vector<double>{1.0 / 16, 1.0 / 64} : std::vector<double>{0.25, 1.0 / 16, 1.0 / 64})
    settings.push_back({"size", a, false});

  std::vector<std::vector<RunOutcome>> outcomes(settings.size(), std::vector<RunOutcome>(seeds));
  std::atomic<std::size_t> next{0};
  const std::size_t total = settings.size() * seeds;
  std::atomic<int> done{0};
  auto worker = [&]() {
    for (std::size_t k; (k = next++) < total;) {
      outcomes[k / seeds][k % seeds] = run_one(settings[k / seeds], 1000 + k % seeds, duration, skip);
      std::fprintf(stderr, "\rbench_speed_accuracy: %d / %zu runs", ++done, total);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  std::fprintf(stderr, "\n");

  // The first order's finest is the exact update's finest (its own limit is the same model).
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  std::string machine = "unknown CPU";
  if (FILE* f = std::fopen("/proc/cpuinfo", "r")) {
    char line[512];
    while (std::fgets(line, sizeof line, f))
      if (std::string(line).rfind("model name", 0) == 0) {
        machine = std::string(line).substr(std::string(line).find(':') + 2);
        machine.erase(machine.find_last_not_of("\n") + 1);
        break;
      }
    std::fclose(f);
  }
  machine += ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " + std::to_string(jobs) +
             " runs at a time (cost: each run's own thread CPU time)";
  std::vector<analysis::Table> blocks;
  Summary finest_interval;
  for (const std::string knob : {"interval", "first_order", "noiseless", "t_icolmin", "per_species", "size"}) {
    analysis::Table t;
    t.comments.push_back("speed against accuracy, knob " + knob + ": standard scene, C = 0.6043, " +
                         std::to_string(seeds) + " seeds per setting, " + std::to_string(duration) +
                         " s runs, the first " + std::to_string(skip) +
                         " s skipped; rel_*: (value - finest) / finest, with the combined standard error");
    t.comments.push_back("machine: " + machine);
    t.comments.push_back("command: " + command);
    t.keys = {{"holds", "knob"}, {"knob", knob}};
    t.columns = {"value", "paper", "runs", "collapsed", "cpu_s_per_sim_s", "cpu_error", "within_error"};
    for (int k = 0; k < kObservables; ++k) {
      t.columns.push_back(kObservableNames[k]);
      t.columns.push_back(std::string(kObservableNames[k]) + "_error");
    }
    for (int k = 0; k < kObservables; ++k) {
      t.columns.push_back(std::string("rel_") + kObservableNames[k]);
      t.columns.push_back(std::string("rel_") + kObservableNames[k] + "_error");
    }
    Summary finest;
    bool have_finest = false;
    for (std::size_t i = 0; i < settings.size(); ++i) {
      if (settings[i].knob != knob) continue;
      const Summary s = summarise(outcomes[i]);
      if (!have_finest && s.runs > 1) {
        finest = knob == "first_order" ? finest_interval : s;
        have_finest = true;
      }
      if (knob == "interval" && settings[i].value == 0.0025) finest_interval = s;
      std::vector<double> row{settings[i].value,
                              settings[i].paper ? 1.0 : 0.0,
                              double(s.runs),
                              double(s.collapsed),
                              s.mean[kObservables],
                              s.error[kObservables],
                              0.0};
      for (int k = 0; k < kObservables; ++k) {
        row.push_back(s.mean[k]);
        row.push_back(s.error[k]);
      }
      // Within error: every observable within two combined standard errors of the finest (a
      // difference beyond that happens by chance for about 1 in 20 observables per setting).
      bool within = s.runs > 1 && s.collapsed == 0;
      for (int k = 0; k < kObservables; ++k) {
        // Phases are compared as differences (rad), the rest relative to the finest.
        const bool phase = std::string(kObservableNames[k]).find("phase") != std::string::npos;
        const double scale = phase ? 1.0 : finest.mean[k];
        const double rel = (s.mean[k] - finest.mean[k]) / scale,
                     rel_error = std::hypot(s.error[k], finest.error[k]) / std::abs(scale);
        // The c's drive response is 6 microns against the p's 0.4 mm: too small to judge here.
        const std::string name = kObservableNames[k];
        const bool judged = name != "drive_amp_c" && name != "drive_phase_c";
        if (judged && std::isfinite(rel) && std::abs(rel) > 2 * rel_error) within = false;
        row.push_back(rel);
        row.push_back(rel_error);
      }
      row[6] = within ? 1.0 : 0.0;
      t.rows.push_back(row);
    }
    blocks.push_back(t);
  }
  analysis::write_tables(out_path, blocks);
  std::fprintf(stderr, "bench_speed_accuracy: wrote %s\n", out_path.c_str());
  return 0;
}
