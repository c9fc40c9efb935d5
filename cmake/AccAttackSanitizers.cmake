# Sanitizer and fuzzing builds (issue 8). Included from the top CMakeLists.txt before any target
# is defined, so the flags reach every project target (libraries, CLI, tests, fuzz targets).
# Third-party libraries (libsumo, muParser, pugixml, GoogleTest) come prebuilt from Debian and are
# not instrumented.
#
#   -DACC_ATTACK_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer (GCC or Clang);
#                             tools/run-sanitizers.sh builds build-asan/ with it.
#   -DACC_ATTACK_FUZZ=ON      libFuzzer targets in tests/fuzz (Clang only; implies the
#                             sanitizers and adds coverage instrumentation to the library code);
#                             tools/run-fuzz.sh builds build-fuzz/ with CC=clang CXX=clang++.
option(ACC_ATTACK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ACC_ATTACK_FUZZ "Build the libFuzzer targets in tests/fuzz (needs Clang)" OFF)

if(ACC_ATTACK_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ACC_ATTACK_FUZZ=ON needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}; "
                      "configure a fresh build dir with CC=clang CXX=clang++")
endif()

if(ACC_ATTACK_SANITIZE OR ACC_ATTACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "^(GNU|Clang)$")
    message(FATAL_ERROR "ACC_ATTACK_SANITIZE needs GCC or Clang, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(ACC_ATTACK_SANITIZER_FLAGS
      -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${ACC_ATTACK_SANITIZER_FLAGS})
  add_link_options(${ACC_ATTACK_SANITIZER_FLAGS})
  message(STATUS "acc-attack: ASan + UBSan enabled (${ACC_ATTACK_SANITIZER_FLAGS})")
endif()

if(ACC_ATTACK_FUZZ)
  # Coverage feedback for libFuzzer in all project code; only the fuzz executables link the
  # libFuzzer main (-fsanitize=fuzzer, in tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
  message(STATUS "acc-attack: libFuzzer targets enabled (tests/fuzz)")
endif()
