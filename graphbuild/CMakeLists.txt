find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)

# The graph builder's pieces, linked by the executable and by the tests.
add_library(graphbuild_core STATIC
  graph_json.cpp
  heatmap.cpp
  motion_graph.cpp
  progress.cpp
  synthesis.cpp
  tables.cpp
)
target_include_directories(graphbuild_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graphbuild_core PUBLIC motion::motion Boost::graph PRIVATE nlohmann_json::nlohmann_json PNG::PNG
                      motion_warnings)

add_executable(graphbuild
  main.cpp
  build_command.cpp
  clip_commands.cpp
  experiment_commands.cpp
  fk_command.cpp
  info_command.cpp
  matrix_command.cpp
  synth_command.cpp
)
target_link_libraries(graphbuild PRIVATE graphbuild_core CLI11::CLI11 nlohmann_json::nlohmann_json motion_warnings)
install(TARGETS graphbuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
