find_package(CLI11 REQUIRED)

add_executable(graphbuild
  main.cpp
  info_command.cpp
  fk_command.cpp
)
target_link_libraries(graphbuild PRIVATE motion::motion CLI11::CLI11 nlohmann_json::nlohmann_json motion_warnings)
install(TARGETS graphbuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
