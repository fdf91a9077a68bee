# One helper registers every test with its area label (engine, init, analysis, figures, ...).
# The binaries whose tests take a second or two in all are also of the tier `unit` (`ctest -L
# unit`, seconds): each runs as one CTest test, because the labels of discovered tests cannot be
# lists; the others are discovered test by test.
include(GoogleTest)
function(granseg_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE granseg_sim GTest::gtest_main granseg_warnings)
  target_compile_definitions(${name} PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if("unit" IN_LIST ARGN)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${label};unit")
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

granseg_test(test_primitives engine unit)
# The C++ sources follow .clang-format (make format applies it): checked with every make test.
file(GLOB_RECURSE granseg_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/sim/*.cpp ${PROJECT_SOURCE_DIR}/sim/*.hpp ${PROJECT_SOURCE_DIR}/analysis/*.cpp
     ${PROJECT_SOURCE_DIR}/analysis/*.hpp ${PROJECT_SOURCE_DIR}/app/*.cpp ${PROJECT_SOURCE_DIR}/app/*.hpp
     ${PROJECT_SOURCE_DIR}/figures/*.cpp ${PROJECT_SOURCE_DIR}/figures/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
     ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp)
find_program(GRANSEG_CLANG_FORMAT clang-format)
if(GRANSEG_CLANG_FORMAT)
  add_test(NAME format_check COMMAND ${GRANSEG_CLANG_FORMAT} --style=file:${PROJECT_SOURCE_DIR}/.clang-format --dry-run
                                     --Werror ${granseg_sources})
  set_tests_properties(format_check PROPERTIES LABELS "format;unit")
endif()
granseg_test(test_physics engine)
granseg_test(test_engine engine)
granseg_test(test_scene_file engine unit)
granseg_test(test_initial init)
granseg_test(test_paper_params init)
granseg_test(test_stability stability)
add_test(NAME cli_run_resume_and_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:granseg> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_run_resume_and_errors PROPERTIES LABELS "engine;reliability")
# Hostile input (tests/data/hostile/): crashes, runs without end and outputs that replaced what
# they should not, each refused or run correctly.
add_test(NAME cli_hostile_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_input.sh $<TARGET_FILE:granseg> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_hostile_input PROPERTIES LABELS "engine;reliability")
# On a file system without locks (flock failing with ENOLCK, through a preloaded shim) a run warns
# and goes on.
# A full disk or a file-size limit stops a run cleanly and resumably (test_full_disk.sh).
add_test(NAME cli_run_on_a_full_disk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_full_disk.sh $<TARGET_FILE:granseg> ${CMAKE_CURRENT_SOURCE_DIR}/data/small.toml)
set_tests_properties(cli_run_on_a_full_disk PROPERTIES LABELS "engine;reliability")
# A fixed corpus of mutated scene files through `granseg info`: a message or a scene, never a
# crash, a hang or an undocumented exit code (GRANSEG_FUZZ_SEED draws another corpus).
# The clients of our files are Debian's (python3-h5py, python3-mdanalysis, python3-ase, ffmpeg;
# scripts/install-deps.sh --test), so the interop test runs Debian's python, not another on PATH.
find_program(GRANSEG_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME interop_clients_read_our_files
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_interop.sh $<TARGET_FILE:granseg> $<TARGET_FILE:granseg-figure>
                 ${GRANSEG_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(interop_clients_read_our_files PROPERTIES LABELS interop TIMEOUT 180)

# The unit, engine and init tests again in a tree of their own built with AddressSanitizer and
# UBSan: about 5 minutes of build and 2 of tests on two cores.
add_test(NAME sanitized_unit_engine_init
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sanitized.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sanitize)
set_tests_properties(sanitized_unit_engine_init PROPERTIES LABELS sanitize TIMEOUT 2400)

add_test(NAME speed_accuracy_chart_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_speed_accuracy.sh ${PROJECT_BINARY_DIR})
set_tests_properties(speed_accuracy_chart_quick PROPERTIES LABELS bench TIMEOUT 300)

add_test(NAME scene_files_fuzzed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_fuzz.sh $<TARGET_FILE:granseg> ${PROJECT_SOURCE_DIR})
set_tests_properties(scene_files_fuzzed PROPERTIES LABELS "engine;reliability" TIMEOUT 180)
add_library(flock_unsupported MODULE flock_unsupported.c)
add_test(NAME cli_run_without_locks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_no_locks.sh $<TARGET_FILE:granseg>
                 $<TARGET_FILE:flock_unsupported> ${CMAKE_CURRENT_SOURCE_DIR}/data/small.toml)
set_tests_properties(cli_run_without_locks PROPERTIES LABELS "engine;reliability")

# Analysis: measures on exactly known configurations, fits, and the run-file paths.
foreach(t test_analysis_measures test_analysis_fits test_analysis_io test_analysis_domains)
  granseg_test(${t} analysis unit)
  target_link_libraries(${t} PRIVATE granseg_analysis)
endforeach()
target_compile_definitions(test_analysis_io PRIVATE GRANSEG_EXE="$<TARGET_FILE:granseg>")
add_dependencies(test_analysis_io granseg)

# Figure claims (label `figures`): one setup test regenerates every figure's data and its
# controls' (the figure rerun with the paper's mechanism removed, figures.toml) at the quick
# profile (cached runs are reused, so only the first run of a fresh clone simulates), then one
# test per figure computes its outcome (reproduced, not reproduced, not resolved) from the data
# and the controls and fails when it differs from paper_params/outcomes.toml, either way; one
# more per figure fails unless each simulated control fails a condition carrying its mechanism
# (skipped where the figure is not expected to be reproduced). The same checks run on
# paper-profile data where it exists, and are skipped where it does not.
# The tests write their figures and tables under the build folder, so they never replace what
# `make figN` left in figures/out/; the run cache (runs/cache/) is shared with `make figN`.
set(test_figures ${CMAKE_BINARY_DIR}/figures-out)
add_test(NAME figures_quick_data
         COMMAND granseg-figure make all --profile quick --jobs 2 --granseg $<TARGET_FILE:granseg> --out ${test_figures})
set_tests_properties(figures_quick_data PROPERTIES FIXTURES_SETUP quick_figures LABELS figures TIMEOUT 1800)
# make discrepancies' chain (plan, runs, tables, studies/study.gp) on its smallest study at the
# quick profile: the noise's two readings on the standard scene, 12 runs of 40 s at 1/16 tray.
add_test(NAME discrepancies_quick_study5
         COMMAND granseg-figure make study5 --profile quick --jobs 2 --granseg $<TARGET_FILE:granseg> --out ${test_figures})
set_tests_properties(discrepancies_quick_study5 PROPERTIES LABELS figures TIMEOUT 600)
foreach(fig IN LISTS GRANSEG_FIGURE_IDS)
  add_test(NAME figure_claim_${fig} COMMAND granseg-figure check ${fig} --profile quick --out ${test_figures})
  set_tests_properties(figure_claim_${fig} PROPERTIES FIXTURES_REQUIRED quick_figures LABELS figures)
  add_test(NAME figure_control_${fig} COMMAND granseg-figure check ${fig} --controls --profile quick --out ${test_figures})
  set_tests_properties(figure_control_${fig} PROPERTIES FIXTURES_REQUIRED quick_figures LABELS figures SKIP_RETURN_CODE 77)
  add_test(NAME figure_claim_${fig}_paper COMMAND granseg-figure check ${fig} --profile paper --skip-missing)
  set_tests_properties(figure_claim_${fig}_paper PROPERTIES LABELS figures SKIP_RETURN_CODE 77)
endforeach()
# make nightly's report with --reference, on the quick tables: no drift against themselves, drift
# against a moved reference value (tests/test_nightly_report.sh).
add_test(NAME nightly_report_drift_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_nightly_report.sh $<TARGET_FILE:granseg-figure> ${test_figures})
set_tests_properties(nightly_report_drift_quick PROPERTIES FIXTURES_REQUIRED quick_figures LABELS nightly)
# The workflows (.github/workflows/): parsed, every run step a Makefile target or a project script;
# then the nightly's own script end to end at the quick profile.
add_test(NAME ci_workflows_and_nightly_script
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ci_workflows.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${test_figures})
set_tests_properties(ci_workflows_and_nightly_script PROPERTIES FIXTURES_REQUIRED quick_figures LABELS ci TIMEOUT 900)
# The report page (build/figures-out/index.html) in a real headless browser: every image loads,
# every figure's outcome word is there; a screenshot beside it.
add_test(NAME report_page_in_a_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_report_page.sh $<TARGET_FILE:granseg-figure> ${test_figures})
set_tests_properties(report_page_in_a_browser PROPERTIES FIXTURES_REQUIRED quick_figures LABELS report TIMEOUT 300)

# Every claim's negative controls (tables without the paper's mechanism, on which it must fail)
# and a positive control each (it can pass).
add_executable(test_claims test_claims.cpp)
target_link_libraries(test_claims PRIVATE granseg_figures GTest::gtest_main granseg_warnings)
target_compile_definitions(test_claims PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The claims on their control tables: under a second, so also of the tier unit (one CTest test).
add_test(NAME test_claims COMMAND test_claims)
set_tests_properties(test_claims PROPERTIES LABELS "figures;unit")

# The plan's cost model: its schedule and the form of its estimate.
add_executable(test_cost_model test_cost_model.cpp)
target_link_libraries(test_cost_model PRIVATE granseg_figures GTest::gtest_main granseg_warnings)
target_compile_definitions(test_cost_model PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME test_cost_model COMMAND test_cost_model)
set_tests_properties(test_cost_model PROPERTIES LABELS "figures;unit")

# The nightly's drift check against committed reference measures, with its negative controls.
add_executable(test_drift test_drift.cpp)
target_link_libraries(test_drift PRIVATE granseg_figures GTest::gtest_main granseg_warnings)
target_compile_definitions(test_drift PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME test_drift COMMAND test_drift)
set_tests_properties(test_drift PROPERTIES LABELS "nightly;unit")

# The same figure target through a Slurm job array (skipped without a Slurm controller).
add_test(NAME figure_pipeline_on_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:granseg-figure>)
set_tests_properties(figure_pipeline_on_slurm PROPERTIES LABELS "slurm;figures" SKIP_RETURN_CODE 77 TIMEOUT 600)

# Several runs per point (time series mean, pooled Voronoi histogram), on tiny runs.
add_test(NAME figure_several_runs_per_point
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_figure_runs.sh $<TARGET_FILE:granseg-figure> $<TARGET_FILE:granseg>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(figure_several_runs_per_point PROPERTIES LABELS figures TIMEOUT 300)

# An installed prefix (cmake --install) from which granseg-figure make fig5 works.
add_test(NAME figures_from_an_installed_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(figures_from_an_installed_prefix PROPERTIES FIXTURES_REQUIRED quick_figures LABELS figures
                     TIMEOUT 600)

# plan's cost estimate against a measured run (within a factor 2), and its total line.
add_test(NAME figure_plan_cost_estimate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plan_cost.sh $<TARGET_FILE:granseg-figure> $<TARGET_FILE:granseg>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(figure_plan_cost_estimate PROPERTIES LABELS figures TIMEOUT 300)

# The run cache's keys and invalidation, and refusal of bad figure or profile names.
add_test(NAME figure_cache_keys_and_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_figure_cache.sh $<TARGET_FILE:granseg-figure> ${PROJECT_SOURCE_DIR})
set_tests_properties(figure_cache_keys_and_errors PROPERTIES LABELS "figures;reliability")
