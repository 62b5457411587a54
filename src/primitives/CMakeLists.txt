burrow_add_module(primitives
  SOURCES src/quintic.cpp src/primitives.cpp
  PUBLIC_DEPS burrow::core)

burrow_add_test(quintic_test SOURCES test/quintic_test.cpp LIBS burrow::primitives)
burrow_add_test(primitives_test SOURCES test/primitives_test.cpp LIBS burrow::primitives)
