# The vehicle side links no simulator (docs/architecture.md "Vehicle and simulator"): each target's
# transitive link closure is written at configure time, and ctest checks it (and, for the vehicle's
# ROS nodes, the binaries' NEEDED entries) with tests/link_interface/check_link_interface.cmake.

# burrow_link_closure(<target> <out-var>)
#   Every item <target> links, transitively: targets by their real name (aliases resolved), other
#   items (files, -l flags, plain names) as written, each as "<item>\t<first item that pulled it
#   in>". Private dependencies count: every burrow library is static, so they end up on the link
#   line of whoever links the library. Generator expressions are resolved as for the build tree
#   ($<BUILD_INTERFACE:x> and $<LINK_ONLY:x> are x, $<INSTALL_INTERFACE:x> is nothing; any other
#   one counts with its content, which can only add items: the check errs towards failing).
function(burrow_link_closure target out)
  set(result "")
  set(queue "${target}")
  set(seen "")
  set(parent_${target} "")
  while(queue)
    list(POP_FRONT queue item)
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${item}")
    string(MAKE_C_IDENTIFIER "${item}" key)
    if(NOT "${item}" STREQUAL "${target}")
      list(APPEND result "${item}\t${_from_${key}}")
    endif()
    if(NOT TARGET "${item}")
      continue()
    endif()
    get_target_property(type "${item}" TYPE)
    get_target_property(imported "${item}" IMPORTED)
    set(deps "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY" AND NOT imported)
      get_target_property(direct "${item}" LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface "${item}" INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    if(imported AND NOT type STREQUAL "INTERFACE_LIBRARY")
      foreach(prop IMPORTED_LOCATION IMPORTED_LOCATION_RELEASE IMPORTED_LOCATION_NOCONFIG
                   IMPORTED_LOCATION_RELWITHDEBINFO IMPORTED_LOCATION_DEBUG)
        get_target_property(loc "${item}" ${prop})
        if(loc)
          list(APPEND deps "${loc}")
        endif()
      endforeach()
    endif()
    foreach(dep IN LISTS deps)
      # Links made from another directory are recorded as "<item>::@(<directory id>)" and "::@".
      string(REGEX REPLACE "::@\\(.*\\)$" "" dep "${dep}")
      if(dep STREQUAL "" OR dep STREQUAL "::@")
        continue()
      endif()
      if(dep MATCHES "^\\$<INSTALL_INTERFACE:")
        continue()
      endif()
      while(dep MATCHES "^\\$<[^:>]+:(.*)>$")
        set(dep "${CMAKE_MATCH_1}")
      endwhile()
      string(REGEX REPLACE "^\\$<[^>]*>$" "" dep "${dep}")
      if(dep STREQUAL "")
        continue()
      endif()
      if(TARGET "${dep}")
        get_target_property(real "${dep}" ALIASED_TARGET)
        if(real)
          set(dep "${real}")
        endif()
      endif()
      if(NOT dep IN_LIST seen)
        string(MAKE_C_IDENTIFIER "${dep}" dep_key)
        if(NOT DEFINED _from_${dep_key})
          set(_from_${dep_key} "${item}")
        endif()
        list(APPEND queue "${dep}")
      endif()
    endforeach()
  endwhile()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# What the vehicle side must not reach: the simulator's modules and their libraries.
set(BURROW_SIMULATOR_TARGETS burrow_sim burrow_scenario burrow_scenario_config burrow_ros_sim)
set(BURROW_SIMULATOR_LIBRARIES embree assimp cairo)

# burrow_link_interface_tests(): one ctest per vehicle-side target that exists (label
# link_interface; the ROS nodes' also ros), plus the controls that the same check finds the
# simulator where it is.
function(burrow_link_interface_tests)
  if(NOT BURROW_BUILD_TESTS)
    return()
  endif()
  set(dir ${PROJECT_BINARY_DIR}/link_interface)
  set(script ${PROJECT_SOURCE_DIR}/tests/link_interface/check_link_interface.cmake)
  find_program(BURROW_READELF NAMES readelf)
  find_program(BURROW_NM NAMES nm)
  set(libraries burrow_core burrow_cloud burrow_io burrow_primitives burrow_planning burrow_mapping
                burrow_mobility burrow_navigation burrow_terrain burrow_mission burrow_vehicle
                burrow_estimation burrow_exploration burrow_control burrow_sysid burrow_config
                burrow_ros)
  set(nodes local_planner_node mobility_services_node local_mapper_node terrain_node
            mid_level_planner_node controller_node mission_node)
  string(REPLACE ";" "," forbidden_targets "${BURROW_SIMULATOR_TARGETS}")
  string(REPLACE ";" "," forbidden_libraries "${BURROW_SIMULATOR_LIBRARIES}")
  foreach(t IN LISTS libraries nodes ITEMS burrow_scenario sim_node)
    if(NOT TARGET ${t})
      continue()
    endif()
    burrow_link_closure(${t} closure)
    string(REPLACE ";" "\n" text "${closure}")
    file(WRITE ${dir}/${t}.txt "${text}\n")
  endforeach()
  foreach(t IN LISTS libraries nodes)
    if(NOT TARGET ${t})
      continue()
    endif()
    set(args -DCLOSURE=${dir}/${t}.txt -DTARGET_NAME=${t} -DMODE=forbid
             "-DFORBIDDEN_TARGETS=${forbidden_targets}" "-DFORBIDDEN_LIBRARIES=${forbidden_libraries}")
    set(labels link_interface)
    if(t IN_LIST nodes)
      # The binary too: no simulator library among its NEEDED entries, no scenario symbol in it.
      list(APPEND args -DBINARY=$<TARGET_FILE:${t}> -DREADELF=${BURROW_READELF} -DNM=${BURROW_NM})
      list(APPEND labels ros)
    endif()
    add_test(NAME link_interface.${t} COMMAND ${CMAKE_COMMAND} ${args} -P ${script})
    set_tests_properties(link_interface.${t} PROPERTIES LABELS "${labels}" TIMEOUT 60)
  endforeach()
  # Controls: the check must find the simulator where it is, or it proves nothing.
  if(TARGET burrow_scenario)
    add_test(NAME link_interface.control.burrow_scenario
      COMMAND ${CMAKE_COMMAND} -DCLOSURE=${dir}/burrow_scenario.txt -DTARGET_NAME=burrow_scenario
              -DMODE=require "-DFORBIDDEN_TARGETS=burrow_sim" "-DFORBIDDEN_LIBRARIES=embree,assimp,cairo"
              -P ${script})
    set_tests_properties(link_interface.control.burrow_scenario PROPERTIES LABELS link_interface
                         TIMEOUT 60)
  endif()
  if(TARGET sim_node)
    add_test(NAME link_interface.control.sim_node
      COMMAND ${CMAKE_COMMAND} -DCLOSURE=${dir}/sim_node.txt -DTARGET_NAME=sim_node -DMODE=require
              "-DFORBIDDEN_TARGETS=burrow_sim,burrow_scenario" "-DFORBIDDEN_LIBRARIES=embree,assimp"
              -DBINARY=$<TARGET_FILE:sim_node> -DREADELF=${BURROW_READELF} -DNM=${BURROW_NM}
              -P ${script})
    set_tests_properties(link_interface.control.sim_node PROPERTIES LABELS "link_interface;ros"
                         TIMEOUT 60)
  endif()
endfunction()
