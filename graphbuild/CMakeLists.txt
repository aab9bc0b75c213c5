find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)

# What only the command line needs: progress bars, heatmap PNGs, clip tables.
add_library(graphbuild_core STATIC
  heatmap.cpp
  inputs.cpp
  motion_output.cpp
  progress.cpp
  tables.cpp
)
target_include_directories(graphbuild_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graphbuild_core PUBLIC motion::motion CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json PNG::PNG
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
)
target_link_libraries(graphbuild PRIVATE graphbuild_core CLI11::CLI11 nlohmann_json::nlohmann_json motion_warnings)
target_compile_definitions(graphbuild PRIVATE MOTIONGRAPH_VERSION="${PROJECT_VERSION}")
install(TARGETS graphbuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
