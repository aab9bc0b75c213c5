find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)

add_executable(graphbuild
  main.cpp
  fk_command.cpp
  heatmap.cpp
  info_command.cpp
  matrix_command.cpp
)
target_link_libraries(graphbuild PRIVATE motion::motion CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG motion_warnings)
install(TARGETS graphbuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
