cmake_minimum_required(VERSION 3.25)
project(burrow VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Autonomy stack for hybrid aerial-ground robots in GPS-denied places")

option(BURROW_BUILD_TESTS "Build the unit tests" ON)
option(BURROW_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(BURROW_BUILD_APPS "Build the burrow command line tool" ON)
option(BURROW_BUILD_ROS "Build the ROS 1 adapter (needs roscpp)" OFF)
option(BURROW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BURROW_WERROR "Treat warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(BurrowWarnings)
include(BurrowSanitizers)
include(BurrowHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

if(BURROW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Modules in dependency order: core <- algorithms <- sim/config <- apps/ros.
set(BURROW_MODULES core cloud io primitives planning mapping mobility navigation terrain vehicle estimation exploration mission control sysid sim meshing scenario config)
# Developers may build a subset, e.g. -DBURROW_ONLY_MODULES="core;cloud" (empty: all).
set(BURROW_ONLY_MODULES "" CACHE STRING "Build only these modules (semicolon list); empty builds all")
foreach(module IN LISTS BURROW_MODULES)
  if(BURROW_ONLY_MODULES AND NOT module IN_LIST BURROW_ONLY_MODULES)
    continue()
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

# The ROS adapter comes before the apps: `burrow replay` and `burrow sim --record` use it.
if(BURROW_BUILD_ROS AND EXISTS ${PROJECT_SOURCE_DIR}/ros/CMakeLists.txt)
  add_subdirectory(ros)
endif()
if(BURROW_BUILD_APPS AND TARGET burrow::config AND EXISTS ${PROJECT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
if(BURROW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# --- install + package config -------------------------------------------------
include(CMakePackageConfigHelpers)
# Static libraries export their private dependencies as link-only; the package config must find them.
set(BURROW_EXTRA_DEPENDENCIES "")
if(TARGET burrow::io OR TARGET burrow::terrain)
  string(APPEND BURROW_EXTRA_DEPENDENCIES "set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)\nfind_dependency(PCL COMPONENTS common io kdtree sample_consensus)\n")
endif()
if(TARGET burrow::meshing)
  string(APPEND BURROW_EXTRA_DEPENDENCIES "set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)\nfind_dependency(PCL COMPONENTS common search kdtree features filters surface)\n")
endif()
if(TARGET burrow::sim)
  string(APPEND BURROW_EXTRA_DEPENDENCIES "find_dependency(embree 3)\nfind_dependency(assimp)\n")
endif()
if(TARGET burrow::terrain_report OR TARGET burrow::scenario)
  string(APPEND BURROW_EXTRA_DEPENDENCIES "find_dependency(nlohmann_json)\nfind_dependency(PkgConfig)\npkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)\n")
endif()
if(TARGET burrow::mapping)
  string(APPEND BURROW_EXTRA_DEPENDENCIES "find_dependency(octomap)\n")
endif()
if(TARGET burrow::sysid)
  string(APPEND BURROW_EXTRA_DEPENDENCIES "find_dependency(NLopt)\n")
endif()
configure_package_config_file(cmake/burrowConfig.cmake.in
  ${PROJECT_BINARY_DIR}/burrowConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burrow)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/burrowConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT burrowTargets NAMESPACE burrow:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burrow)
install(FILES ${PROJECT_BINARY_DIR}/burrowConfig.cmake ${PROJECT_BINARY_DIR}/burrowConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burrow)

if(BURROW_BUILD_TESTS)
  # Builds a separate project against the installed package (see tests/consumer).
  add_test(NAME consumer.install_and_build
    COMMAND ${CMAKE_COMMAND}
      -DBURROW_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DBURROW_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DCONSUMER_WORK_DIR=${PROJECT_BINARY_DIR}/consumer
      -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer.install_and_build PROPERTIES LABELS "consumer" TIMEOUT 600)
endif()

# The vehicle side links no simulator: link closures and ctest checks (cmake/BurrowLinkInterface.cmake),
# at the end of the top-level directory, when every target exists.
include(BurrowLinkInterface)
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL burrow_link_interface_tests)
