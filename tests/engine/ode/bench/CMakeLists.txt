# bench_ode: times the paper's 10-vehicle, 200 s Case 3 per integrator (Google Benchmark).
# Not a test: no timing is asserted anywhere. Run it with tools/bench_ode.sh.
add_executable(bench_ode bench_ode.cpp)
target_link_libraries(bench_ode PRIVATE accattack::core benchmark::benchmark)
target_compile_definitions(bench_ode PRIVATE ACC_ATTACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_ode PRIVATE ${PROJECT_SOURCE_DIR}/tests)
if(ACC_ATTACK_WITH_SUMO)
  # The same case on embedded SUMO, for comparison.
  target_link_libraries(bench_ode PRIVATE accattack::sumo)
  target_compile_definitions(bench_ode PRIVATE ACC_ATTACK_BENCH_SUMO=1)
endif()
accattack_set_warnings(bench_ode)
set_target_properties(bench_ode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
