find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(burrow burrow/main.cpp burrow/demo_command.cpp)
target_link_libraries(burrow PRIVATE burrow::planning burrow::config CLI11::CLI11 fmt::fmt burrow_warnings)

# Subcommands owned by later modules are compiled in when their module exists.
if(TARGET burrow::terrain AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/terrain_command.cpp)
  target_sources(burrow PRIVATE burrow/terrain_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::terrain)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_TERRAIN=1)
endif()
if(TARGET burrow::scenario AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/sim_command.cpp)
  target_sources(burrow PRIVATE burrow/sim_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::scenario)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_SIM=1)
endif()
# `burrow replay` and `burrow sim --record` need the ROS adapter (librosbag); only when it is built.
if(TARGET burrow::ros AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/replay_command.cpp)
  target_sources(burrow PRIVATE burrow/replay_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::ros nlohmann_json::nlohmann_json)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_ROS=1)
endif()
install(TARGETS burrow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
