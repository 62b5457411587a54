# A project outside the burrow tree that uses the installed package (OMPL tests/cmake_export style).
cmake_minimum_required(VERSION 3.25)
project(burrow_consumer LANGUAGES CXX)
find_package(burrow REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE burrow::planning)
