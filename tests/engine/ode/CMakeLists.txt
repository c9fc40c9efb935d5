# Tests of the reference ODE engine (issue 4). The unit tests need no SUMO: they build and pass
# with -DACC_ATTACK_WITH_SUMO=OFF. The SUMO comparison runs both engines on the paper cases.
accattack_add_gtest(ode_tests
  SOURCES
    integrators_test.cpp
    ode_scenario_test.cpp
    ode_engine_test.cpp
  LABELS unit)
if(NOT ACC_ATTACK_WITH_SUMO)
  target_compile_definitions(ode_tests PRIVATE ACC_ATTACK_TEST_WITHOUT_SUMO=1)
endif()

if(ACC_ATTACK_WITH_SUMO)
  accattack_add_gtest(ode_sumo_tests
    SOURCES sumo_vs_ode_test.cpp
    LIBS accattack::sumo
    LABELS integration)
else()
  message(STATUS "acc-attack: ACC_ATTACK_WITH_SUMO=OFF: ode_tests built, the SUMO-vs-ODE "
                 "comparison (ode_sumo_tests) left out; run --engine ode")
endif()

# bench_ode: Google Benchmark of the 10-vehicle, 200 s paper case per integrator (not a test).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
else()
  message(STATUS "acc-attack bench_ode: Google Benchmark not found, benchmark not built")
endif()
