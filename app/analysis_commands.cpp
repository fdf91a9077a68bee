#include "app/analysis_commands.hpp"

#include <cstdio>

#include "analysis/insitu.hpp"
#include "analysis/run_file.hpp"
#include "analysis/tables.hpp"

namespace granseg::app {
using namespace granseg::analysis;
namespace {

int run_analyze(const AnalyzeOptions& o) {
  const AnalysisOutput out = analyze(o);
  for (const auto& w : out.warnings) std::fprintf(stderr, "granseg analyze: warning: %s\n", w.c_str());
  for (const auto& [name, table] : out.tables) {
    const std::string path = out.prefix + "." + name + ".dat";
    write_table(path, table);
    std::printf("wrote %s\n", path.c_str());
  }
  if (o.write_h5) {
    write_analysis(o.run_file, out.groups);
    std::printf("wrote /analysis/{");
    for (std::size_t k = 0; k < out.groups.size(); ++k) std::printf("%s%s", k ? "," : "", out.groups[k].name.c_str());
    std::printf("} in %s\n", o.run_file.c_str());
  }
  return 0;
}

// The table on stdout (and to --output); exit 4 when a fit did not converge.
int run_fit(const FitOptions& o) {
  const FitOutput out = fit(o);
  for (const auto& w : out.warnings) std::fprintf(stderr, "granseg fit: warning: %s\n", w.c_str());
  std::printf("%s", format_table(out.table).c_str());
  if (!out.converged) {
    std::fprintf(stderr, "granseg fit: %s\n", out.message.c_str());
    return 4;
  }
  if (!o.output.empty()) write_table(o.output, out.table);
  return 0;
}

int run_export(const ExportOptions& o) {
  const std::size_t frames = export_run(o);
  std::fprintf(stderr, "granseg: wrote %s (%zu frames, %s, lengths in %s, velocities in %s/s, masses in kg)\n",
               o.output.c_str(), frames, o.format.c_str(), o.length_unit.c_str(), o.length_unit.c_str());
  return 0;
}

}  // namespace

AnalysisCommands::AnalysisCommands(CLI::App& app) {
  auto& a = analyze_options_;
  analyze_ =
      app.add_subcommand("analyze", "measure W, available area, Voronoi densities, temperatures from a run file");
  analyze_->add_option("run", a.run_file, "run file (H5MD) written by granseg run")->required();
  analyze_->add_option("--measure", a.measures, "comma list of W, area, voronoi, temperature")->capture_default_str();
  analyze_->add_option("-o,--output-prefix", a.prefix,
                       "tables go to PREFIX.<measure>.dat (default: run file without .h5)");
  analyze_->add_option("--from", a.from, "use only stored frames with t >= this, s");
  analyze_->add_option("--to", a.to, "use only stored frames with t <= this, s");
  analyze_->add_option("--pixel", a.stripe.pixel, "W: pixel side in units of R_c")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  analyze_->add_option("--blur", a.stripe.blur, "W: Gaussian standard deviation in units of R_c (0 = none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  analyze_->add_option("--threshold", a.stripe.threshold, "W: blurred coverage above which a pixel is in a c domain")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  analyze_->add_option("--bins", a.bins, "voronoi: histogram bins over [0, rho_max]")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  analyze_->add_option("--rho-max", a.rho_max, "voronoi: upper end of the histogram")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  analyze_->add_option("--min-peak", a.min_peak, "voronoi: ignore peaks lower than this fraction of the highest bin")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  analyze_->add_flag("!--no-h5", a.write_h5, "do not write /analysis into the run file");

  auto& f = fit_options_;
  fit_ = app.add_subcommand("fit", "fit saturation values (W(t), available area(t)) or the W_sat(C) transition");
  fit_->add_option("form", f.form, "saturation or transition")
      ->required()
      ->check(CLI::IsMember({"saturation", "transition"}));
  fit_->add_option("tables", f.files,
                   "saturation: one table per run (runs at the same parameters) from granseg analyze; transition: a C, "
                   "W_sat, error table")
      ->required();
  fit_->add_option("--column", f.column, "saturation: the column to fit, e.g. W_m or available_area");
  fit_->add_option("--from", f.from, "saturation: fit only rows with time_s >= this, s");
  fit_->add_option("--compacity", f.compacity, "saturation: C to print (default: the tables' 'compacity' key)");
  fit_->add_option("--c-column", f.c_column, "transition: compacity column")->capture_default_str();
  fit_->add_option("--w-column", f.w_column, "transition: W_sat column")->capture_default_str();
  fit_->add_option("--error-column", f.error_column, "transition: error column (absent: unweighted)")
      ->capture_default_str();
  fit_->add_option("-o,--output", f.output, "also write the result table to this file");

  auto& e = export_options_;
  export_ = app.add_subcommand("export",
                               "write a run's stored frames as extended XYZ (OVITO, ASE) or a LAMMPS text dump "
                               "(OVITO, VMD, MDAnalysis)");
  export_->add_option("run", e.run_file, "run file (H5MD) written by granseg run")
      ->required()
      ->check(CLI::ExistingFile);
  export_
      ->add_option("--format", e.format,
                   "extxyz, lammps-dump, or lammps-data (one frame: box, masses, atoms, MDAnalysis's topology)")
      ->required()
      ->check(CLI::IsMember({"extxyz", "lammps-dump", "lammps-data"}));
  export_
      ->add_option("--length-unit", e.length_unit,
                   "m, mm or um for positions, radii, box (velocities per s); mm sizes a disk as the clients "
                   "size an atom")
      ->capture_default_str()
      ->check(CLI::IsMember({"m", "mm", "um"}));
  export_->add_option("--frames", e.frames, "stored frames FIRST:LAST[:STRIDE], 0-based, inclusive (default: all)");
  export_->add_option("-o,--output", e.output, "output file")->required();
}

bool AnalysisCommands::parsed() const { return analyze_->parsed() || fit_->parsed() || export_->parsed(); }

int AnalysisCommands::run() const {
  if (analyze_->parsed()) return run_analyze(analyze_options_);
  if (export_->parsed()) return run_export(export_options_);
  return run_fit(fit_options_);
}

CLI::Validator insitu_measure_validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          parse_insitu_measures(s);
          return "";
        } catch (const std::invalid_argument& e) { return e.what(); }
      },
      "W,area,temperature", "MEASURES");
}

}  // namespace granseg::app
