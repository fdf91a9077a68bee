# cmake -D PROFILES=... -D COUNTS=... -D OBJECTS=... -D TRAINING=... -D SCENE=... -D STAMP=... -P train.cmake
# GCC names a count after its object's absolute path with '/' turned into '#', in the folder
# -fprofile-generate= or -fprofile-use= gives: the training's counts are renamed for the objects
# of granseg_sim (OBJECTS) that are compiled with them.
file(GLOB_RECURSE old_counts ${PROFILES}/*.gcda)
if(old_counts)
  file(REMOVE ${old_counts})
endif()
execute_process(COMMAND ${TRAINING} ${SCENE} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "granseg_pgo_training failed (${status}); configure with -DGRANSEG_PGO=OFF to build without it")
endif()
file(GLOB_RECURSE counts ${PROFILES}/*.gcda)
if(NOT counts)
  message(FATAL_ERROR "the training run wrote no profile under ${PROFILES}")
endif()
string(REPLACE "/" "#" object_prefix "${OBJECTS}/")
file(MAKE_DIRECTORY ${COUNTS})
foreach(count IN LISTS counts)
  get_filename_component(name ${count} NAME)
  string(REGEX REPLACE "^.*#" "" source_count "${name}")  # engine.cpp.gcda
  file(COPY_FILE ${count} ${COUNTS}/${object_prefix}${source_count})
endforeach()
file(TOUCH ${STAMP})
