cmake_minimum_required(VERSION 3.25)
project(granseg VERSION 0.8.0 LANGUAGES C CXX)

# The physics model version enters the run cache key: bump it whenever a change alters
# trajectories for the same scene and seed, and say what changed in CHANGELOG.md. (Scenes without
# Langevin forces, which no figure runs, also carry their loop in the key: figures/pipeline/plan.cpp.)
set(GRANSEG_MODEL_VERSION 4)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(GRANSEG_BUILD_TESTS "Build the CTest suite" ON)
option(GRANSEG_BUILD_BENCH "Build the benchmarks in bench/" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GSL REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Random: the optional boost_mt19937_64 stream
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)

# Strict warnings on our own targets only, as errors unless GRANSEG_WERROR=OFF (another compiler
# may warn where Debian 12's GCC 12 does not).
option(GRANSEG_WERROR "Warnings as errors on granseg's own targets" ON)
add_library(granseg_warnings INTERFACE)
target_compile_options(granseg_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${GRANSEG_WERROR}>:-Werror>)

# -DGRANSEG_SANITIZE=address,undefined: every target built with those sanitizers (and without the
# profile-guided build); the CTest test sanitized_unit_engine_init builds such a tree and runs the
# unit, engine and init tests in it.
set(GRANSEG_SANITIZE "" CACHE STRING "comma list of -fsanitize= checks, e.g. address,undefined")
if(GRANSEG_SANITIZE)
  add_compile_options(-fsanitize=${GRANSEG_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GRANSEG_SANITIZE})
endif()

add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(app)
add_subdirectory(figures)
if(GRANSEG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GRANSEG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# cmake --install build --prefix PREFIX: the programs in PREFIX/bin, the scenes, claims and gnuplot
# scripts in PREFIX/share/granseg, where an installed granseg-figure finds them (its runs and
# figures then go under the working directory).
install(TARGETS granseg granseg-figure RUNTIME DESTINATION bin)
install(DIRECTORY paper_params/ DESTINATION share/granseg/paper_params)
install(DIRECTORY figures/ DESTINATION share/granseg/figures
        FILES_MATCHING PATTERN "*.gp" PATTERN "*.measures.dat" PATTERN "README.md"
        PATTERN "pipeline" EXCLUDE PATTERN "out" EXCLUDE)
install(FILES README.md LICENSE CITATION.cff DESTINATION share/doc/granseg)
