cmake_minimum_required(VERSION 3.25)
project(motiongraph VERSION 0.1.0 LANGUAGES CXX)

option(MOTION_BUILD_TESTS "Build the unit, CLI and benchmark programs" ON)
option(MOTION_BUILD_EXAMPLES "Build the example programs (the demo data generator)" ON)
option(MOTION_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(MOTION_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(MOTION_PYTHON "Build the Python module motiongraph (pybind11) and its tests" OFF)
option(MOTION_MPI "Run graphbuild build and distances under mpirun or srun (OpenMPI; docs/cluster.md)" OFF)
option(MOTION_NATIVE "Optimize for this machine's processor (-march=native); OFF for portable binaries" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(MOTION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MOTION_FUZZ)
  # Coverage instrumentation for the library too, so the fuzzer sees into the parser.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF 2.7 REQUIRED)
find_package(Boost 1.74 REQUIRED)

# Warnings for our own targets only, so that dependencies' headers stay quiet.
add_library(motion_warnings INTERFACE)
target_compile_options(motion_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion
                       # GCC 12 warns falsely on "literal" + std::string (GCC bug 105329).
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(MOTION_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 AVX-512 intrinsics headers trip the uninitialized warnings (GCC bug 105593).
  target_compile_options(motion_warnings INTERFACE -Wno-maybe-uninitialized -Wno-uninitialized)
endif()

include(GNUInstallDirs)
add_subdirectory(libmotion)
add_subdirectory(graphbuild)
if(MOTION_BUILD_EXAMPLES OR MOTION_BUILD_TESTS)
  add_subdirectory(examples)
endif()
if(MOTION_PYTHON)
  add_subdirectory(python)
endif()
if(MOTION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
