find_package(octomap REQUIRED)

burrow_add_module(mapping
  SOURCES src/voxel_grid3.cpp src/traversability_layer.cpp src/local_map.cpp src/astar.cpp
          src/astar_appendix.cpp
  PUBLIC_DEPS burrow::core
  PRIVATE_DEPS octomap octomath)

burrow_add_test(voxel_grid3_test SOURCES test/voxel_grid3_test.cpp LIBS burrow::mapping)
burrow_add_test(astar_test SOURCES test/astar_test.cpp LIBS burrow::mapping)
burrow_add_test(local_map_test SOURCES test/local_map_test.cpp LIBS burrow::mapping)
# OctoMap's inline iterators trip -Wnull-dereference at -O2.
set_source_files_properties(src/local_map.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
burrow_add_test(astar_terrain_test SOURCES test/astar_terrain_test.cpp LIBS burrow::mapping)
