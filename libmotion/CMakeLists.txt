add_library(motion
  src/alignment.cpp
  src/files.cpp
  src/blend.cpp
  src/bvh.cpp
  src/clip_distance.cpp
  src/experiment_page.cpp
  src/features.cpp
  src/feet.cpp
  src/fitting.cpp
  src/foot_lock.cpp
  src/gltf.cpp
  src/graph_builder.cpp
  src/graph_io.cpp
  src/graph_summary.cpp
  src/input_error.cpp
  src/json_input.cpp
  src/kinematics.cpp
  src/leg_ik.cpp
  src/metric.cpp
  src/minima.cpp
  src/motion_graph.cpp
  src/parallel.cpp
  src/path_search.cpp
  src/perceptual.cpp
  src/process_group.cpp
  src/quality.cpp
  src/period.cpp
  src/prefault.cpp
  src/resample.cpp
  src/score_histogram.cpp
  src/scoring.cpp
  src/skeleton.cpp
  src/synthesis.cpp
  src/timewarp.cpp
  src/transitions.cpp
  src/viewer_page.cpp
  src/walk_log.cpp
  src/work_share.cpp
)
add_library(motion::motion ALIAS motion)
# The web pages' files (the experiment, the viewer), compiled in (cmake/embed_files.cmake).
foreach(page experiment viewer)
  file(GLOB page_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/${page}/*)
  set(page_header ${CMAKE_CURRENT_BINARY_DIR}/generated/${page}_page_files.hpp)
  add_custom_command(OUTPUT ${page_header}
    COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web/${page} -DOUT=${page_header}
            -DNAME=${page}_page_files -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${page_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "Embedding the ${page} page")
  target_sources(motion PRIVATE ${page_header})
endforeach()
target_include_directories(motion PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(motion PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(motion PUBLIC cxx_std_20)
if(MOTION_NATIVE)
  # The scoring kernels are vectorized with Eigen; AVX2/AVX-512 roughly double their speed. Public,
  # because Eigen's alignment, and with it the ABI of Eigen types, follows the instruction set:
  # whoever links the library must be built the same way.
  target_compile_options(motion PUBLIC -march=native)
endif()
# Boost.Graph is header-only for what the library uses (strongly connected components) and stays
# out of the public headers, so users of the installed package need no Boost.
target_link_libraries(motion PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Threads::Threads TinyGLTF::TinyGLTF
                      $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:motion_warnings>)
set_target_properties(motion PROPERTIES EXPORT_NAME motion POSITION_INDEPENDENT_CODE ON)

install(TARGETS motion EXPORT motionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

if(MOTION_MPI)
  # MPI's world as a process_group (<motion/mpi_group.hpp>): a target of its own, so that the
  # library and whoever links it alone need no MPI.
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(motion_mpi mpi/mpi_group.cpp)
  add_library(motion::mpi ALIAS motion_mpi)
  target_link_libraries(motion_mpi PUBLIC motion MPI::MPI_CXX PRIVATE $<BUILD_INTERFACE:motion_warnings>)
  set_target_properties(motion_mpi PROPERTIES EXPORT_NAME mpi POSITION_INDEPENDENT_CODE ON)
  install(TARGETS motion_mpi EXPORT motionTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(DIRECTORY include/motion DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT motionTargets NAMESPACE motion:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motion)

include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/motionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/motionConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motion)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/motionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/motionConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/motionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motion)
