# System identification (thesis §3.5.2, issue 18): the thrust rating from a hover log, the tuning
# procedure as simulated step tests, and the gain search (nlopt, derivative-free). Vehicle side:
# control, vehicle and core only (no simulator, no YAML, no plotting).
find_package(NLopt REQUIRED)

burrow_add_module(sysid
  SOURCES
    src/hover_log.cpp
    src/thrust_rating.cpp
    src/hover_flight.cpp
    src/floors.cpp
    src/step_tests.cpp
    src/gain_search.cpp
  PUBLIC_DEPS burrow::core burrow::vehicle burrow::control
  PRIVATE_DEPS NLopt::nlopt fmt::fmt)

burrow_add_test(sysid_hover_log_test SOURCES test/hover_log_test.cpp LIBS burrow::sysid)
burrow_add_test(sysid_thrust_rating_test SOURCES test/thrust_rating_test.cpp LIBS burrow::sysid)
burrow_add_test(sysid_hover_flight_test SOURCES test/hover_flight_test.cpp LIBS burrow::sysid)
burrow_add_test(sysid_floors_test SOURCES test/floors_test.cpp LIBS burrow::sysid)
burrow_add_test(sysid_step_tests_test SOURCES test/step_tests_test.cpp LIBS burrow::sysid)
burrow_add_test(sysid_gain_search_test SOURCES test/gain_search_test.cpp LIBS burrow::sysid)
