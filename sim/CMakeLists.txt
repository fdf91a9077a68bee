configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/granseg_version.hpp @ONLY)

add_library(granseg_sim STATIC
  engine.cpp neighbours.cpp scene_io.cpp initial.cpp h5md_writer.cpp)
target_include_directories(granseg_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(granseg_sim
  PUBLIC Eigen3::Eigen GSL::gsl Boost::headers tomlplusplus::tomlplusplus hdf5::hdf5
  PRIVATE granseg_warnings)

add_executable(granseg main.cpp)
# The command also carries `analyze`, `fit` and `run --measure`; the engine library does not.
target_link_libraries(granseg PRIVATE granseg_sim granseg_analysis CLI11::CLI11 granseg_warnings)
