configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/granseg_version.hpp @ONLY)

set(granseg_sim_sources engine.cpp collapse.cpp neighbours.cpp scene_io.cpp toml_read.cpp initial.cpp h5md_writer.cpp checkpoint_file.cpp run_lock.cpp storage.cpp)
# The AVX-512 partner scan (vector_scan.cpp), x86-64 only: compiled for AVX-512 and without
# floating-point contraction, so that each lane rounds as the scalar loop does; the engine asks
# the CPU before calling it (vector_scan_available).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx512vl GRANSEG_COMPILER_HAS_AVX512)
set(granseg_sim_definitions "")
set(granseg_vector_scan_objects "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND GRANSEG_COMPILER_HAS_AVX512)
  add_library(granseg_vector_scan OBJECT vector_scan.cpp)
  target_compile_options(granseg_vector_scan PRIVATE -mavx512f -mavx512vl -ffp-contract=off)
  target_include_directories(granseg_vector_scan PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(granseg_vector_scan PRIVATE granseg_warnings)
  set(granseg_sim_definitions GRANSEG_VECTOR_SCAN)
  set(granseg_vector_scan_objects $<TARGET_OBJECTS:granseg_vector_scan>)
endif()
add_library(granseg_sim STATIC ${granseg_sim_sources} ${granseg_vector_scan_objects})
target_compile_definitions(granseg_sim PRIVATE ${granseg_sim_definitions})
# What the engine library's sources need, shared with its instrumented twin (training/). Every
# include names its layer from the top ("sim/engine.hpp", "analysis/measures.hpp"), so the one
# include root is the project's (and the build's, for sim/granseg_version.hpp).
set(granseg_sim_includes ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set(granseg_sim_dependencies Eigen3::Eigen GSL::gsl Boost::headers tomlplusplus::tomlplusplus hdf5::hdf5)
target_include_directories(granseg_sim PUBLIC ${granseg_sim_includes})
target_link_libraries(granseg_sim PUBLIC ${granseg_sim_dependencies} PRIVATE granseg_warnings)

# Profile-guided optimisation: the engine is compiled once instrumented, run on a training set of
# scenes (training/), and compiled again with the counts, which lay out its hot loops and
# inline by what they do: 1.08-1.10x on the update windows, the same bits (docs/performance.md).
# GCC only; Release builds by default.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT GRANSEG_SANITIZE)
  set(pgo_default ON)
else()
  set(pgo_default OFF)
endif()
option(GRANSEG_PGO "Profile-guided build of the engine (GCC)" ${pgo_default})
if(GRANSEG_PGO)
  # Its files in a folder of its own: the training's raw counts under pgo/training/, and under
  # pgo/counts/ each count where -fprofile-use=pgo/counts looks for it (that folder followed by
  # the absolute path of the object it belongs to).
  set(GRANSEG_PGO_DIR ${CMAKE_CURRENT_BINARY_DIR}/pgo)
  set(GRANSEG_PGO_STAMP ${GRANSEG_PGO_DIR}/profile.stamp)
  set(GRANSEG_PGO_OBJECT_DIR ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/granseg_sim.dir)
  add_subdirectory(training)
  add_dependencies(granseg_sim granseg_pgo_profile)
  # Only the event loop and the neighbour lists, where the time goes, are compiled with the
  # counts (new counts recompile them). Partial training: what the training never ran is
  # optimised as without a profile.
  set_source_files_properties(engine.cpp neighbours.cpp PROPERTIES
    OBJECT_DEPENDS ${GRANSEG_PGO_STAMP}
    COMPILE_OPTIONS "-fprofile-use=${GRANSEG_PGO_DIR}/counts;-fprofile-partial-training;-Wno-missing-profile")
endif()
