# The figure pipeline (granseg-figure) and one CMake target per figure: fig1 ... fig15 and
# `figures`. PROFILE (quick, paper) and JOBS come from the environment at build time, so the
# top-level Makefile can pass them without reconfiguring.
add_executable(granseg-figure
  pipeline/main.cpp pipeline/plan.cpp pipeline/runner.cpp pipeline/figure_data.cpp pipeline/claims.cpp)
target_link_libraries(granseg-figure PRIVATE granseg_analysis granseg_sim tomlplusplus::tomlplusplus CLI11::CLI11 granseg_warnings)
target_compile_definitions(granseg-figure PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(granseg-figure PRIVATE ${PROJECT_BINARY_DIR}/sim)

set(figure_ids fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig8 fig9 fig10 fig11 fig12 fig13 fig14 fig15)
foreach(fig IN ITEMS ${figure_ids} figures)
  set(id ${fig})
  if(fig STREQUAL "figures")
    set(id all)
  endif()
  add_custom_target(${fig}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_figure.sh $<TARGET_FILE:granseg-figure> ${id}
    DEPENDS granseg granseg-figure
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL VERBATIM
    COMMENT "granseg-figure make ${id} (PROFILE, JOBS, LAUNCHER from the environment)")
endforeach()
