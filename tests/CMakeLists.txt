find_package(GTest REQUIRED)
include(GoogleTest)

# accattack_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...])
# A GoogleTest executable; every TEST becomes a ctest case. Tests find the repository through
# ACC_ATTACK_SOURCE_DIR and the CLI through ACC_ATTACK_BINARY.
function(accattack_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE accattack::core GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    ACC_ATTACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ACC_ATTACK_BINARY="$<TARGET_FILE:acc-attack>")
  add_dependencies(${name} acc-attack)
  accattack_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

accattack_add_gtest(unit_tests
  SOURCES
    unit/ovrv_test.cpp
    unit/idm_test.cpp
    unit/sumo_acc_test.cpp
    unit/sumo_cacc_test.cpp
    unit/linear_test.cpp
    unit/expression_law_test.cpp
    unit/v2v_test.cpp
    unit/actuator_test.cpp
    unit/expression_test.cpp
    unit/sensor_attack_test.cpp
    unit/attack_profile_test.cpp
    unit/acc_controller_test.cpp
    unit/metrics_test.cpp
    unit/junction_test.cpp
    unit/detector_test.cpp
    unit/mitigation_test.cpp
    unit/xml_loader_test.cpp
    unit/csv_test.cpp
    unit/sumo_scenario_test.cpp
  LIBS ZLIB::ZLIB
  LABELS unit)

if(ACC_ATTACK_WITH_SUMO)
  accattack_add_gtest(sumo_integration_tests
    SOURCES
      integration/paper_cases_test.cpp
      integration/sumo_contract_test.cpp
      integration/cli_test.cpp
      integration/out_dir_test.cpp
      integration/report_test.cpp
      integration/traci_test.cpp
      integration/fault_test.cpp
      integration/network_test.cpp
      integration/game_scenarios_test.cpp
      integration/detection_test.cpp
      integration/mitigation_test.cpp
      integration/input_test.cpp
      integration/laws_test.cpp
    LIBS accattack::sumo
    LABELS integration)
  # sumo-gui's colours under Xvfb, read back from its snapshot (libpng).
  find_package(PNG REQUIRED)
  accattack_add_gtest(sumo_gui_tests
    SOURCES integration/gui_test.cpp
    LIBS PNG::PNG
    LABELS integration)
  # Checks inside a run through libsumo itself (a decorator around the adapter).
  accattack_add_gtest(sumo_junction_tests
    SOURCES integration/junction_rules_test.cpp
    LIBS accattack::sumo SUMO::libsumocpp
    LABELS integration)
  # SUMO's own ACC/CACC against the pure laws of model/laws.h, through libsumo (issue 23).
  accattack_add_gtest(sumo_law_tests
    SOURCES integration/sumo_laws_test.cpp
    LIBS SUMO::libsumocpp
    LABELS integration)
endif()

# Optional components' tests, each owning its folder.
foreach(component analysis ode study fuzz install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# The Python API's tests (pytest, Debian's python3-pytest) against build/python.
if(ACC_ATTACK_PYTHON_BUILT)
  add_test(NAME python.pytest
           COMMAND ${ACC_ATTACK_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
    LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ACC_ATTACK_SOURCE_DIR=${PROJECT_SOURCE_DIR};ACC_ATTACK_BINARY=$<TARGET_FILE:acc-attack>")
endif()

