# burrow_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#   Creates library burrow_<name>, alias burrow::<name>, headers under include/, installed and exported.
function(burrow_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(burrow_${name} ${ARG_SOURCES})
    target_include_directories(burrow_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(burrow_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
      $<BUILD_INTERFACE:burrow_warnings>)
    target_compile_features(burrow_${name} PUBLIC cxx_std_23)
  else()
    add_library(burrow_${name} INTERFACE)
    target_include_directories(burrow_${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(burrow_${name} INTERFACE ${ARG_PUBLIC_DEPS})
    target_compile_features(burrow_${name} INTERFACE cxx_std_23)
  endif()
  set_target_properties(burrow_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME burrow_${name})
  add_library(burrow::${name} ALIAS burrow_${name})
  install(TARGETS burrow_${name} EXPORT burrowTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# burrow_add_test(<name> SOURCES ... LIBS ...)
#   One gtest executable per unit (<unit>_test.cpp), registered with gtest_discover_tests.
function(burrow_add_test name)
  if(NOT BURROW_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main burrow_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE BURROW_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# burrow_add_benchmark(<name> SOURCES ... LIBS ...): build/bin/<name>
function(burrow_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark burrow_warnings)
  target_compile_definitions(${name} PRIVATE BURROW_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
endfunction()
