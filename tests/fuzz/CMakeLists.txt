# Fuzzing (issue 8). The regression test replays saved inputs in every build; the libFuzzer
# targets are built only with -DACC_ATTACK_FUZZ=ON and Clang (cmake/AccAttackSanitizers.cmake,
# tools/run-fuzz.sh).
accattack_add_gtest(fuzz_regression_tests
  SOURCES regression_test.cpp
  LABELS unit)
target_include_directories(fuzz_regression_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(ACC_ATTACK_FUZZ)
  foreach(target experiment attacks expression)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE accattack::core)
    target_compile_definitions(fuzz_${target} PRIVATE ACC_ATTACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    accattack_set_warnings(fuzz_${target})
  endforeach()
endif()
