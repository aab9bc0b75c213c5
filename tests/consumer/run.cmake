# Installs the built project into a scratch prefix, then configures, builds and runs the consumer
# and the library example against it: one reads a shared clip, the other builds a graph from
# generated walks (MAKE_WALKS) and writes its JSON and a walk.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
set(flags "")
if(SANITIZE)
  # A sanitized library needs the sanitizer runtimes in whatever links it.
  set(flags -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                        -DEXAMPLE_DIR=${EXAMPLE_DIR} ${flags}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "build failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer ${DATA_DIR}/cmu/131_01.bvh RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc OR NOT out STREQUAL "31 joints, pelvis Hips\n")
  message(FATAL_ERROR "consumer printed '${out}' (exit ${rc})")
endif()

execute_process(COMMAND ${MAKE_WALKS} ${WORK_DIR}/clips RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "make_walks failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/build_graph ${WORK_DIR}/clips ${WORK_DIR}/out
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "transitions \\([0-9]+ bridges\\), 5 of 5 clips, .*followed the path for [0-9.]+ s, ")
  message(FATAL_ERROR "build_graph printed '${out}${err}' (exit ${rc})")
endif()
file(READ ${WORK_DIR}/out/graph.json graph LIMIT 40)
file(READ ${WORK_DIR}/out/walk.bvh walk LIMIT 9)
file(READ ${WORK_DIR}/out/path.bvh path LIMIT 9)
if(NOT graph MATCHES "^[{]\"format\":\"motiongraph-graph/1\"" OR NOT walk MATCHES "^HIERARCHY" OR NOT path MATCHES "^HIERARCHY")
  message(FATAL_ERROR "build_graph wrote '${graph}', '${walk}' and '${path}'")
endif()
