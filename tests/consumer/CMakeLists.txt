# A separate project that uses the installed toolkit the way a pipeline tool would.
cmake_minimum_required(VERSION 3.25)
project(motion_consumer LANGUAGES CXX)
find_package(motion REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE motion::motion)
