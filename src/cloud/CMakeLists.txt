# burrow::cloud: point-cloud processing for the local planner (thesis §6.2.1, §6.3.2).
# Depends on burrow::core only; PCL is used by the benchmark, never by this library.
burrow_add_module(cloud
  SOURCES
    src/voxel_grid.cpp
    src/dust_filter.cpp
    src/ground_surface.cpp
    src/processor.cpp
    src/synthetic_scan.cpp
    src/validation.cpp
  PUBLIC_DEPS burrow::core)

burrow_add_test(voxel_grid_test SOURCES test/voxel_grid_test.cpp LIBS burrow::cloud)
burrow_add_test(dust_filter_test SOURCES test/dust_filter_test.cpp LIBS burrow::cloud)
burrow_add_test(ground_surface_test SOURCES test/ground_surface_test.cpp LIBS burrow::cloud)
burrow_add_test(cloud_processor_test SOURCES test/processor_test.cpp LIBS burrow::cloud)
burrow_add_test(synthetic_scan_test SOURCES test/synthetic_scan_test.cpp LIBS burrow::cloud)
