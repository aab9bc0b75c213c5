# The procedural walk generator: the project's own demo data, used by the README demo and by
# tests that need no external motion capture.
add_library(walkgen STATIC walkgen/procedural_walk.cpp)
target_include_directories(walkgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/walkgen)
target_link_libraries(walkgen PUBLIC motion::motion PRIVATE motion_warnings)

find_package(CLI11 REQUIRED)
add_executable(make_walks walkgen/make_walks.cpp)
target_link_libraries(make_walks PRIVATE walkgen CLI11::CLI11 motion_warnings)

# The library's API from clips to a graph and a walk (docs/library.md); the package consumer test
# builds the same source against the installed toolkit.
add_executable(build_graph library/build_graph.cpp)
target_link_libraries(build_graph PRIVATE motion::motion motion_warnings)
