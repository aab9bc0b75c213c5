# A separate project that uses the installed toolkit the way a pipeline tool would.
cmake_minimum_required(VERSION 3.25)
project(motion_consumer LANGUAGES CXX)
find_package(motion REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE motion::motion)
# The library example of docs/library.md, built against the installed package.
add_executable(build_graph ${EXAMPLE_DIR}/library/build_graph.cpp)
target_link_libraries(build_graph PRIVATE motion::motion)
