find_package(Catch2 2.13 REQUIRED)

# Real motion capture stays outside the tree; tests read it from ../shared/data.
set(MOTION_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared BVH data")

add_library(test_main STATIC test_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

add_executable(unit_tests
  bvh_test.cpp
  bvh_errors_test.cpp
  feet_test.cpp
  files_test.cpp
  gltf_test.cpp
  heatmap_test.cpp
  kinematics_test.cpp
  metric_test.cpp
  minima_test.cpp
  period_test.cpp
  perceptual_test.cpp
  reference_test.cpp
  resample_test.cpp
  prefault_test.cpp
  score_histogram_test.cpp
  scoring_test.cpp
  timewarp_test.cpp
  transitions_test.cpp
  graph_test.cpp
  walkgen_test.cpp
  path_test.cpp
  process_group_test.cpp
  viewer_page_test.cpp
  fuzz_test.cpp
)
target_link_libraries(unit_tests PRIVATE test_main motion::motion walkgen graphbuild_core nlohmann_json::nlohmann_json
                      TinyGLTF::TinyGLTF PkgConfig::cairo
                      motion_warnings)
target_compile_definitions(unit_tests PRIVATE MOTION_DATA_DIR="${MOTION_DATA_DIR}"
                           MOTION_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus"
                           MOTION_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
# libmotion's own headers too, for the tests of its internal parts (score_histogram.hpp).
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz ${PROJECT_SOURCE_DIR}/libmotion/src)

include(Catch)
# A test whose name does not reach ctest whole (discovery splits names at ';') would match nothing
# and pass; -w NoTests makes "no test matched" a failure, and the check below refuses such names.
catch_discover_tests(unit_tests EXTRA_ARGS -w NoTests)
file(GLOB test_sources ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  file(STRINGS ${source} cases REGEX "TEST_CASE\\(\"[^\"]*;")
  if(cases)
    message(FATAL_ERROR "${source}: a test name holds ';', which ctest discovery splits: ${cases}")
  endif()
endforeach()

add_subdirectory(cli)

# The kernel against the numpy formulation of the metric (tests/bench/numpy_metric.py).
add_test(NAME numpy_formulation_agrees
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/numpy_agrees.py $<TARGET_FILE:graphbuild> ${MOTION_DATA_DIR})

# The experiment page in headless Chromium, driven by puppeteer-core (scripts/install-deps.sh
# installs both); its screenshots stay in the build folder as the test's artifacts.
add_test(NAME browser.experiment_page
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/browser/experiment_test.mjs $<TARGET_FILE:graphbuild> ${MOTION_DATA_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/browser_work)

# The viewer page in headless Chromium (puppeteer-core), a synthesized walk and its log beside
# source clips and the graph; its screenshots stay in the build folder as the test's artifacts.
add_test(NAME browser.viewer_page
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_test.mjs $<TARGET_FILE:graphbuild> ${MOTION_DATA_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/viewer_work)

# glTF exports of every kind of clip, and of synth, path and period, through the Khronos glTF
# validator and three.js (npm packages from scripts/install-deps.sh).
add_test(NAME gltf.validator_and_threejs
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/browser/gltf_test.mjs $<TARGET_FILE:graphbuild> ${MOTION_DATA_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/gltf_work)

# A separate CMake project that finds the installed package and links motion::motion.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -DSANITIZE=${MOTION_SANITIZE}
          -DDATA_DIR=${MOTION_DATA_DIR} -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples -DMAKE_WALKS=$<TARGET_FILE:make_walks>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

if(MOTION_FUZZ)
  foreach(target bvh metric graph votes path)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${target} PRIVATE motion::motion walkgen)
  endforeach()
endif()

if(MOTION_MPI)
  # build and distances under real mpirun: the same bytes for 1, 2, 3 ranks; failing ranks.
  foreach(case build distances faults)
    add_test(NAME mpi.${case}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_cases.py ${case} $<TARGET_FILE:graphbuild>
              ${MPIEXEC_EXECUTABLE} ${MOTION_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_work)
    # Each case runs up to 3 ranks on the 2 cores: alone, so that the others do not slow it down.
    set_tests_properties(mpi.${case} PROPERTIES RUN_SERIAL ON TIMEOUT 900)
  endforeach()
endif()

# Benchmarks: built with the tests, run by hand (figures in docs/performance.md), never by ctest.
add_executable(bench_scoring bench/bench_scoring.cpp)
target_link_libraries(bench_scoring PRIVATE motion::motion motion_warnings)
target_compile_definitions(bench_scoring PRIVATE MOTION_DATA_DIR="${MOTION_DATA_DIR}")
add_executable(bench_cluster bench/bench_cluster.cpp)
target_link_libraries(bench_cluster PRIVATE motion::motion motion_warnings)
target_compile_definitions(bench_cluster PRIVATE MOTION_DATA_DIR="${MOTION_DATA_DIR}")

# Every public header compiles on its own: each names what it needs.
file(GLOB public_headers ${PROJECT_SOURCE_DIR}/libmotion/include/motion/*.hpp)
set(header_sources "")
foreach(header ${public_headers})
  get_filename_component(name ${header} NAME_WE)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <motion/${name}.hpp>\n")
  list(APPEND header_sources ${source})
endforeach()
add_library(headers_alone OBJECT ${header_sources})
target_link_libraries(headers_alone PRIVATE motion::motion motion_warnings)

if(MOTION_PYTHON)
  # The Python module against the command line (tests/python, pytest from Debian's python3-pytest).
  add_test(NAME python.pytest
    COMMAND ${MOTION_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:motiongraph_python>;MOTION_DATA_DIR=${MOTION_DATA_DIR};GRAPHBUILD=$<TARGET_FILE:graphbuild>")
  # `import motiongraph` from an installed tree: the build installed into a scratch prefix.
  add_test(NAME python.installed
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/python_install
            -DSITE=${MOTION_PYTHON_INSTALL_DIR} -DPYTHON=${MOTION_PYTHON_EXECUTABLE}
            -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/python/walkthrough.py -DDATA_DIR=${MOTION_DATA_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/python/installed.cmake)
endif()
