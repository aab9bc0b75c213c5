find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(cairo REQUIRED IMPORTED_TARGET GLOBAL cairo>=1.16)

# What only the command line needs: progress bars, heatmaps (cairo), clip tables.
add_library(graphbuild_core STATIC
  heatmap.cpp
  inputs.cpp
  job.cpp
  motion_output.cpp
  progress.cpp
  tables.cpp
)
target_include_directories(graphbuild_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(MOTION_MPI)
  target_link_libraries(graphbuild_core PRIVATE motion::mpi)
  target_compile_definitions(graphbuild_core PRIVATE MOTION_MPI)
endif()
target_link_libraries(graphbuild_core PUBLIC motion::motion CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json PkgConfig::cairo
                      motion_warnings)

add_executable(graphbuild
  main.cpp
  build_command.cpp
  evaluate_command.cpp
  clip_commands.cpp
  experiment_commands.cpp
  export_command.cpp
  fk_command.cpp
  info_command.cpp
  inspect_command.cpp
  matrix_command.cpp
  path_command.cpp
  synth_command.cpp
  view_command.cpp
)
target_link_libraries(graphbuild PRIVATE graphbuild_core CLI11::CLI11 nlohmann_json::nlohmann_json motion_warnings)
target_compile_definitions(graphbuild PRIVATE MOTIONGRAPH_VERSION="${PROJECT_VERSION}")
install(TARGETS graphbuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
