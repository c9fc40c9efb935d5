cmake_minimum_required(VERSION 3.25)
project(acc-attack VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Stealthy sensor-falsification attacks on ACC vehicles in SUMO")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

option(ACC_ATTACK_WITH_SUMO "Build the SUMO engine (needs the Debian package sumo)" ON)
option(ACC_ATTACK_BUILD_TESTS "Build the test suite" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(AccAttackWarnings)
include(AccAttackSanitizers)
include(AccAttackRequireAll)
accattack_require(ACC_ATTACK_WITH_SUMO "the SUMO engine (ACC_ATTACK_WITH_SUMO=OFF)" "configure with ACC_ATTACK_WITH_SUMO=ON")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(muparser REQUIRED CONFIG)
find_package(pugixml REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
# GiNaC 1.8 (Debian libginac-dev): the attack functions' exact derivatives (attack/expression_derivative.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac>=1.8)
find_package(ZLIB REQUIRED)  # SUMO reads .xml.gz; so does the scenario reader
if(ACC_ATTACK_WITH_SUMO)
  find_package(SUMO REQUIRED CONFIG PATHS /usr/share/sumo/cmake)
endif()

add_subdirectory(plugin)
option(ACC_ATTACK_WITH_PYTHON "Build the Python module accattack (needs pybind11-dev)" ON)
accattack_require(ACC_ATTACK_WITH_PYTHON "the Python module (ACC_ATTACK_WITH_PYTHON=OFF)" "configure with ACC_ATTACK_WITH_PYTHON=ON")
if(ACC_ATTACK_WITH_PYTHON)
  add_subdirectory(python)
endif()

# cmake --install (bin/, lib/, include/accattack/, lib/cmake/accattack/, share/acc-attack/) and
# cpack -G DEB.
include(AccAttackInstall)

accattack_require(ACC_ATTACK_BUILD_TESTS "the test suite (ACC_ATTACK_BUILD_TESTS=OFF)" "configure with ACC_ATTACK_BUILD_TESTS=ON")
if(ACC_ATTACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
