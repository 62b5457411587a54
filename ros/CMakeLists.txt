# ROS 1 adapter (Debian 12's ROS Noetic packages, plain CMake: no catkin). Built only when
# BURROW_BUILD_ROS is ON and roscpp is found; see docs/ros.md.
#
# Two quirks of Debian's ROS 1 are handled here:
# - its message headers spell allocators the pre-C++20 way; cmake/ros_messages.py writes corrected
#   copies of the affected system headers into the build tree, searched before /usr/include, so
#   the adapter compiles as C++23 like the core;
# - rosbag's headers include the ROS 2 pluginlib/class_loader (Debian builds rosbag's encryption
#   plugins with them), whose include directories are not on the default path.

find_package(PkgConfig REQUIRED)
pkg_check_modules(BURROW_ROSCPP QUIET IMPORTED_TARGET roscpp tf2_ros std_msgs sensor_msgs nav_msgs
                  geometry_msgs visualization_msgs rosgraph_msgs)
find_library(BURROW_ROSBAG_LIB rosbag)
find_library(BURROW_ROSBAG_STORAGE_LIB rosbag_storage)
find_program(BURROW_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(BURROW_ROSCORE roscore)
if(NOT BURROW_ROSCPP_FOUND OR NOT BURROW_ROSBAG_LIB OR NOT BURROW_ROSBAG_STORAGE_LIB
   OR NOT EXISTS /usr/lib/gencpp/gen_cpp.py OR NOT BURROW_ROS_PYTHON)
  message(WARNING "BURROW_BUILD_ROS: ROS 1 not found (roscpp, rosbag, gencpp); the ROS adapter is "
                  "skipped. Install it with: BURROW_WITH_ROS=1 scripts/install-deps.sh")
  return()
endif()
if(NOT TARGET burrow::planning OR NOT TARGET burrow::config)
  message(WARNING "BURROW_BUILD_ROS: the ROS adapter needs the planning and config modules; skipped")
  return()
endif()
message(STATUS "burrow: ROS 1 adapter enabled (roscpp ${BURROW_ROSCPP_roscpp_VERSION})")

# --- C++20-compatible system message headers + burrow_msgs --------------------------------------
set(BURROW_ROS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
execute_process(
  COMMAND ${BURROW_ROS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_messages.py shim ${BURROW_ROS_GEN_DIR}
  RESULT_VARIABLE shim_rc OUTPUT_QUIET)
if(NOT shim_rc EQUAL 0)
  message(FATAL_ERROR "ros/cmake/ros_messages.py shim failed (${shim_rc})")
endif()

set(BURROW_MSG_FILES msg/PositionTarget.msg msg/PlannerStatus.msg msg/MissionStatus.msg
                     msg/RotorCommand.msg msg/ControllerStatus.msg msg/ExplorationStatus.msg
                     srv/MobilityService.srv)
set(BURROW_MSG_HEADERS "")
set(BURROW_MSG_SOURCES "")
foreach(f IN LISTS BURROW_MSG_FILES)
  get_filename_component(name ${f} NAME_WE)
  list(APPEND BURROW_MSG_HEADERS ${BURROW_ROS_GEN_DIR}/burrow_msgs/${name}.h)
  list(APPEND BURROW_MSG_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
list(APPEND BURROW_MSG_HEADERS ${BURROW_ROS_GEN_DIR}/burrow_msgs/MobilityServiceRequest.h
     ${BURROW_ROS_GEN_DIR}/burrow_msgs/MobilityServiceResponse.h)
add_custom_command(
  OUTPUT ${BURROW_MSG_HEADERS}
  COMMAND ${BURROW_ROS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_messages.py generate
          ${BURROW_ROS_GEN_DIR} burrow_msgs ${BURROW_MSG_SOURCES}
          -I burrow_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg -I std_msgs:/usr/share/std_msgs/msg
          -I geometry_msgs:/usr/share/geometry_msgs/msg
  DEPENDS ${BURROW_MSG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_messages.py
  COMMENT "gencpp: burrow_msgs"
  VERBATIM)
# Python for burrow_msgs (rostopic echo / hz, rosbag and rospy tools load message classes from it):
# <build>/ros/python/burrow_msgs/{msg,srv}; <build>/ros/setup.sh puts it on PYTHONPATH.
set(BURROW_ROS_PY_DIR ${CMAKE_CURRENT_BINARY_DIR}/python)
set(BURROW_MSG_PY ${BURROW_ROS_PY_DIR}/burrow_msgs/msg/__init__.py
                  ${BURROW_ROS_PY_DIR}/burrow_msgs/srv/__init__.py)
if(EXISTS /usr/lib/genpy/genmsg_py.py)
  add_custom_command(
    OUTPUT ${BURROW_MSG_PY}
    COMMAND ${BURROW_ROS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_messages.py python
            ${BURROW_ROS_PY_DIR} burrow_msgs ${BURROW_MSG_SOURCES}
            -I burrow_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg -I std_msgs:/usr/share/std_msgs/msg
            -I geometry_msgs:/usr/share/geometry_msgs/msg
    DEPENDS ${BURROW_MSG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_messages.py
    COMMENT "genpy: burrow_msgs"
    VERBATIM)
else()
  message(WARNING "BURROW_BUILD_ROS: genpy not found (python3-genpy): no Python for burrow_msgs, "
                  "rostopic cannot read burrow's topics")
  set(BURROW_MSG_PY "")
endif()
add_custom_target(burrow_msgs_generate DEPENDS ${BURROW_MSG_HEADERS} ${BURROW_MSG_PY})

add_library(burrow_ros_deps INTERFACE)
# BEFORE: the corrected headers must shadow /usr/include.
target_include_directories(burrow_ros_deps BEFORE INTERFACE ${BURROW_ROS_GEN_DIR})
target_include_directories(burrow_ros_deps SYSTEM INTERFACE
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils /usr/include/rcutils
  /usr/include/ament_index_cpp)
target_link_libraries(burrow_ros_deps INTERFACE PkgConfig::BURROW_ROSCPP ${BURROW_ROSBAG_LIB}
  ${BURROW_ROSBAG_STORAGE_LIB})
add_dependencies(burrow_ros_deps burrow_msgs_generate)

# --- the adapter libraries --------------------------------------------------------------------
# burrow::ros, the vehicle side: converters and parameters. It links no simulator (burrow::sim,
# burrow::scenario, Embree, assimp, cairo): tests/link_interface checks its link closure and the
# vehicle nodes' NEEDED entries.
add_library(burrow_ros src/conversions.cpp src/parameters.cpp)
add_library(burrow::ros ALIAS burrow_ros)
target_include_directories(burrow_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_ros PUBLIC burrow_ros_deps burrow::planning burrow::config PRIVATE burrow_warnings)
if(TARGET burrow::mobility)
  target_link_libraries(burrow_ros PUBLIC burrow::mobility)
endif()
if(TARGET burrow::terrain)
  target_link_libraries(burrow_ros PUBLIC burrow::terrain)
  target_compile_definitions(burrow_ros PUBLIC BURROW_ROS_HAS_TERRAIN=1)
endif()
if(TARGET burrow::mission)
  target_link_libraries(burrow_ros PUBLIC burrow::mission)
  target_compile_definitions(burrow_ros PUBLIC BURROW_ROS_HAS_MISSION=1)
endif()
# controller_node: the flight and rolling controllers (burrow::control, no simulator; the z
# references of the targets resolve through burrow::mobility).
if(TARGET burrow::control AND TARGET burrow::mobility)
  target_link_libraries(burrow_ros PUBLIC burrow::control)
  target_compile_definitions(burrow_ros PUBLIC BURROW_ROS_HAS_CONTROL=1)
endif()
# mission_node: the exploration mission (burrow::exploration, no simulator).
if(TARGET burrow::exploration)
  target_link_libraries(burrow_ros PUBLIC burrow::exploration)
  target_compile_definitions(burrow_ros PUBLIC BURROW_ROS_HAS_EXPLORATION=1)
endif()
add_dependencies(burrow_ros burrow_msgs_generate)

# burrow::ros_sim, the simulator side: the bag recorder of `burrow sim --record` (a
# burrow::scenario::RunObserver) and what sim_node needs beyond burrow::ros.
if(TARGET burrow::scenario_config)
  add_library(burrow_ros_sim src/bag_recorder.cpp)
  add_library(burrow::ros_sim ALIAS burrow_ros_sim)
  target_link_libraries(burrow_ros_sim PUBLIC burrow_ros burrow::scenario burrow::scenario_config
                        PRIVATE burrow_warnings)
  target_compile_definitions(burrow_ros_sim PUBLIC BURROW_ROS_HAS_SCENARIO=1)
endif()

# --- nodes, laid out as a ROS package in the build tree ---------------------------------------
# <build>/ros/share/burrow_ros holds package.xml, launch/, config/ and rviz/ (symlinks) and the
# node executables, so `ROS_PACKAGE_PATH=<build>/ros/share roslaunch burrow_ros sim.launch` works.
set(BURROW_ROS_PKG_DIR ${CMAKE_CURRENT_BINARY_DIR}/share/burrow_ros)
file(MAKE_DIRECTORY ${BURROW_ROS_PKG_DIR})
configure_file(package.xml ${BURROW_ROS_PKG_DIR}/package.xml COPYONLY)
foreach(dir launch config rviz)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${BURROW_ROS_PKG_DIR}/${dir} SYMBOLIC)
endforeach()

# `source <build>/ros/setup.sh`: roslaunch finds burrow_ros, rostopic finds burrow_msgs.
set(BURROW_ROS_SHARE_DIR ${CMAKE_CURRENT_BINARY_DIR}/share)
configure_file(cmake/setup.sh.in ${CMAKE_CURRENT_BINARY_DIR}/setup.sh @ONLY)

function(burrow_ros_node name)
  add_executable(${name} nodes/${name}.cpp)
  target_link_libraries(${name} PRIVATE burrow_ros ${ARGN} burrow_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${BURROW_ROS_PKG_DIR}/lib)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/burrow_ros)
endfunction()

burrow_ros_node(local_planner_node)
if(TARGET burrow::mobility)
  burrow_ros_node(mobility_services_node)
endif()
if(TARGET burrow::ros_sim)
  burrow_ros_node(sim_node burrow::ros_sim)
endif()
if(TARGET burrow::mapping)
  burrow_ros_node(local_mapper_node burrow::mapping)
endif()
if(TARGET burrow::terrain)
  burrow_ros_node(terrain_node)
endif()
# The mid-level planner owns the hybrid mission and reads its `hybrid:` section with burrow::config.
if(TARGET burrow::mission AND EXISTS ${PROJECT_SOURCE_DIR}/src/config/src/mission_config.cpp)
  burrow_ros_node(mid_level_planner_node)
endif()
if(TARGET burrow::control AND TARGET burrow::mobility)
  burrow_ros_node(controller_node)
endif()
if(TARGET burrow::exploration)
  burrow_ros_node(mission_node)
endif()
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/burrow_ros)
install(DIRECTORY launch config rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/burrow_ros)

if(BURROW_BUILD_TESTS)
  add_subdirectory(test)
endif()
