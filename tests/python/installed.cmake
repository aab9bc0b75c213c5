# Installs the build into PREFIX, then imports motiongraph from PREFIX/SITE alone (the build folder
# off the path) and runs the example walk-through with it.
#   cmake -DBUILD_DIR=... -DPREFIX=... -DSITE=... -DPYTHON=... -DEXAMPLE=... -DDATA_DIR=... -P installed.cmake
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} RESULT_VARIABLE failed
                OUTPUT_QUIET)
if(failed)
  message(FATAL_ERROR "cmake --install failed")
endif()
foreach(file motiongraph.pyi)
  if(NOT EXISTS ${PREFIX}/${SITE}/${file})
    message(FATAL_ERROR "${PREFIX}/${SITE}/${file} was not installed")
  endif()
endforeach()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE} ${PYTHON} -c
          "import motiongraph, os; print(os.path.dirname(motiongraph.__file__))"
  OUTPUT_VARIABLE where OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
if(failed OR NOT where STREQUAL "${PREFIX}/${SITE}")
  message(FATAL_ERROR "import motiongraph from the installed tree failed (found in '${where}')")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE} MPLBACKEND=Agg ${PYTHON} ${EXAMPLE}
          ${DATA_DIR}/locomotion/bandai_namco_2_normal ${PREFIX}/example_output
  RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "the example walk-through failed with the installed module")
endif()
