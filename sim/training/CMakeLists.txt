# The instrumented twin of granseg_sim and its training run, for the profile-guided build
# (GRANSEG_PGO, set up in ../CMakeLists.txt). A directory of its own, because source file
# properties are per directory: here the engine's sources must not depend on the profile that
# their instrumented objects produce.
list(TRANSFORM granseg_sim_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/../ OUTPUT_VARIABLE training_sources)
add_library(granseg_sim_instrumented STATIC ${training_sources} ${granseg_vector_scan_objects})
target_compile_definitions(granseg_sim_instrumented PRIVATE ${granseg_sim_definitions})
target_include_directories(granseg_sim_instrumented PUBLIC ${granseg_sim_includes})
target_link_libraries(granseg_sim_instrumented PUBLIC ${granseg_sim_dependencies})
# One thread, so plain counters are exact and cheap.
target_compile_options(granseg_sim_instrumented PRIVATE -fprofile-generate=${GRANSEG_PGO_DIR}/training
                                                         -fprofile-update=single)

add_executable(granseg_pgo_training pgo_training.cpp)
target_compile_definitions(granseg_pgo_training PRIVATE GRANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(granseg_pgo_training PRIVATE granseg_sim_instrumented granseg_warnings)
target_link_options(granseg_pgo_training PRIVATE -fprofile-generate)
# Not in bin/: it is a build step, not a tool.
set_target_properties(granseg_pgo_training PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Runs the training (old counts first removed: GCC would add to them) and puts each count where
# the compilation of granseg_sim's object of the same source looks for it.
add_custom_command(
  OUTPUT ${GRANSEG_PGO_STAMP}
  COMMAND ${CMAKE_COMMAND} -D PROFILES=${GRANSEG_PGO_DIR}/training
          -D COUNTS=${GRANSEG_PGO_DIR}/counts -D OBJECTS=${GRANSEG_PGO_OBJECT_DIR}
          -D TRAINING=$<TARGET_FILE:granseg_pgo_training>
          -D SCENE=${PROJECT_SOURCE_DIR}/paper_params/quarter_c060.toml -D STAMP=${GRANSEG_PGO_STAMP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/train.cmake
  DEPENDS granseg_pgo_training ${CMAKE_CURRENT_SOURCE_DIR}/train.cmake ${PROJECT_SOURCE_DIR}/paper_params/quarter_c060.toml
          ${PROJECT_SOURCE_DIR}/paper_params/table1.toml
  COMMENT "Training run of the profile-guided engine build"
  VERBATIM)
add_custom_target(granseg_pgo_profile DEPENDS ${GRANSEG_PGO_STAMP})
