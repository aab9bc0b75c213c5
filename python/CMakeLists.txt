# The Python module `motiongraph` (pybind11, docs/python.md), installed into the interpreter's
# site-packages under the install prefix, with its type stubs.
# Debian's interpreter, the one python3-numpy and pybind11-dev are for, before any other on the PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 REQUIRED CONFIG)
# For the tests (tests/CMakeLists.txt), which run this interpreter.
set(MOTION_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")

# NO_EXTRAS: no link-time optimization (the library is not built for it) and no stripping.
pybind11_add_module(motiongraph_python NO_EXTRAS motiongraph_module.cpp)
set_target_properties(motiongraph_python PROPERTIES OUTPUT_NAME motiongraph)
target_link_libraries(motiongraph_python PRIVATE motion::motion motion_warnings)
# The stubs beside the module in the build folder, so that tests and editors find both there.
add_custom_command(TARGET motiongraph_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/motiongraph.pyi $<TARGET_FILE_DIR:motiongraph_python>)

# Where the interpreter looks for modules under a prefix: Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages (for /usr/local), other builds site-packages.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sys, sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/', 'base': '/'}); d = any(s.endswith('dist-packages') for s in sys.path); print((p.replace('site-packages', 'dist-packages') if d else p).lstrip('/'))"
  OUTPUT_VARIABLE python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(MOTION_PYTHON_INSTALL_DIR ${python_site} CACHE STRING "Where `motiongraph` is installed, under the prefix")
install(TARGETS motiongraph_python LIBRARY DESTINATION ${MOTION_PYTHON_INSTALL_DIR})
install(FILES motiongraph.pyi DESTINATION ${MOTION_PYTHON_INSTALL_DIR})
