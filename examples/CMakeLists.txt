# The procedural walk generator: the project's own demo data, used by the README demo and by
# tests that need no external motion capture.
add_library(walkgen STATIC walkgen/procedural_walk.cpp)
target_include_directories(walkgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/walkgen)
target_link_libraries(walkgen PUBLIC motion::motion PRIVATE motion_warnings)

find_package(CLI11 REQUIRED)
add_executable(make_walks walkgen/make_walks.cpp)
target_link_libraries(make_walks PRIVATE walkgen CLI11::CLI11 motion_warnings)
