# The `granseg` command line: run and info (the engine), analyze, fit and export (the analysis
# library). The only place, with granseg-figure's main, that knows CLI11.
add_executable(granseg main.cpp analysis_commands.cpp)
target_link_libraries(granseg PRIVATE granseg_sim granseg_analysis CLI11::CLI11 granseg_warnings)
