# The figure pipeline (granseg-figure) and one CMake target per figure: fig1 ... fig15 and
# `figures`. PROFILE (quick, paper) and JOBS come from the environment at build time, so the
# top-level Makefile can pass them without reconfiguring.
# The pipeline's parts as a library, so that the claim tests (tests/test_claims.cpp) run the
# same checks on their control tables; the executable adds the command line.
add_library(granseg_figures STATIC
  pipeline/plan.cpp pipeline/runner.cpp pipeline/figure_data.cpp pipeline/claims.cpp pipeline/verdict.cpp
  pipeline/movie.cpp pipeline/drift.cpp pipeline/report_page.cpp)
target_link_libraries(granseg_figures PUBLIC granseg_analysis granseg_sim tomlplusplus::tomlplusplus PRIVATE granseg_warnings)
add_executable(granseg-figure pipeline/main.cpp)
target_link_libraries(granseg-figure PRIVATE granseg_figures CLI11::CLI11 granseg_warnings)
target_compile_definitions(granseg-figure PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The figures are the [figN] tables of paper_params/figures.toml, the one list of them (the
# Makefile and the claim tests read it too).
file(STRINGS ${PROJECT_SOURCE_DIR}/paper_params/figures.toml figure_headers REGEX "^\\[fig[0-9]+\\]")
string(REGEX REPLACE "[][]" "" figure_ids "${figure_headers}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/paper_params/figures.toml)
set(GRANSEG_FIGURE_IDS ${figure_ids} CACHE INTERNAL "figures of paper_params/figures.toml")
# `discrepancies`: the sensitivity studies of paper_params/studies.toml (docs/discrepancies.md).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/paper_params/studies.toml)
foreach(fig IN ITEMS ${figure_ids} figures discrepancies)
  set(id ${fig})
  if(fig STREQUAL "figures")
    set(id all)
  elseif(fig STREQUAL "discrepancies")
    set(id studies)
  endif()
  add_custom_target(${fig}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_figure.sh $<TARGET_FILE:granseg-figure> ${id}
    DEPENDS granseg granseg-figure
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL VERBATIM
    COMMENT "granseg-figure make ${id} (PROFILE, JOBS, LAUNCHER from the environment)")
endforeach()
