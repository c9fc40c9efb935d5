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
    ACC_ATTACK_BINARY="$<TARGET_FILE:acc-attack>"
    $<$<BOOL:${ACC_ATTACK_REQUIRE_ALL}>:ACC_ATTACK_REQUIRE_ALL=1>)
  add_dependencies(${name} acc-attack)
  accattack_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Tests sit in the folder of the code they test (tests/model/ for plugin/model/, ...; the
# optional components analysis, engine/ode and study keep their own CMakeLists.txt); the level
# is the ctest label: `unit` (pure maths, no SUMO) or `integration` (real SUMO, sumo, sumo-gui,
# gnuplot, mpirun). docs/testing.md.
accattack_add_gtest(unit_tests
  SOURCES
    model/ovrv_test.cpp
    model/idm_test.cpp
    model/sumo_acc_test.cpp
    model/sumo_cacc_test.cpp
    model/linear_test.cpp
    model/ploeg_test.cpp
    model/path_test.cpp
    model/flatbed_test.cpp
    model/plexe_acc_test.cpp
    model/expression_law_test.cpp
    model/actuator_test.cpp
    model/junction_test.cpp
    attack/expression_test.cpp
    attack/expression_derivative_test.cpp
    attack/sensor_attack_test.cpp
    attack/attack_profile_test.cpp
    pipeline/acc_controller_test.cpp
    pipeline/mitigation_test.cpp
    pipeline/v2v_test.cpp
    detect/detector_test.cpp
    detect/plausibility_test.cpp
    metrics/metrics_test.cpp
    metrics/safety_test.cpp
    io/xml_loader_test.cpp
    io/sumo_scenario_test.cpp
    util/csv_test.cpp
    engine/engine_args_test.cpp
    session/run_options_test.cpp
  LIBS ZLIB::ZLIB
  LABELS unit)

if(ACC_ATTACK_WITH_SUMO)
  accattack_add_gtest(sumo_integration_tests
    SOURCES
      session/paper_cases_test.cpp
      session/fault_test.cpp
      session/network_test.cpp
      session/nonfinite_test.cpp
      engine/sumo_contract_test.cpp
      engine/traci_test.cpp
      engine/game_scenarios_test.cpp
      cli/cli_test.cpp
      io/out_dir_test.cpp
      io/input_test.cpp
      report/report_test.cpp
      report/platoon_reproduce_test.cpp
      detect/detection_test.cpp
      detect/plausibility_run_test.cpp
      pipeline/mitigation_run_test.cpp
      channel/v2v_channel_run_test.cpp
      channel/message_attack_run_test.cpp
      channel/two_channel_run_test.cpp
      model/laws_run_test.cpp
      session/safety_run_test.cpp
      session/probe_run_test.cpp
      session/network_safety_test.cpp
    LIBS accattack::sumo
    LABELS integration)
  # sumo-gui's colours under Xvfb, read back from its snapshot (libpng).
  find_package(PNG REQUIRED)
  find_program(ACC_ATTACK_XVFB_RUN xvfb-run)
  find_program(ACC_ATTACK_SUMO_GUI sumo-gui)
  accattack_require(ACC_ATTACK_XVFB_RUN "xvfb-run (the sumo-gui colour test)" "install xvfb xauth")
  accattack_require(ACC_ATTACK_SUMO_GUI "sumo-gui (the sumo-gui colour test)" "install sumo")
  accattack_add_gtest(sumo_gui_tests
    SOURCES engine/gui_test.cpp
    LIBS PNG::PNG
    LABELS integration)
  # Checks inside a run through libsumo itself (a decorator around the adapter).
  accattack_add_gtest(sumo_junction_tests
    SOURCES engine/junction_rules_test.cpp
    LIBS accattack::sumo SUMO::libsumocpp
    LABELS integration)
  # SUMO's own ACC/CACC against the pure laws of model/laws/, through libsumo (issue 23).
  accattack_add_gtest(sumo_law_tests
    SOURCES model/sumo_laws_test.cpp model/plexe_laws_test.cpp
    LIBS SUMO::libsumocpp
    LABELS integration)
endif()

# Optional components' tests, each owning its folder.
foreach(component analysis engine/ode study fuzz install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# gnuplot draws the figures that the report, plot, roc and synthesize tests read back.
find_program(ACC_ATTACK_GNUPLOT gnuplot)
accattack_require(ACC_ATTACK_GNUPLOT "gnuplot (figures)" "install gnuplot-nox")

# The Python API's tests (pytest, Debian's python3-pytest) against build/python.
accattack_require(ACC_ATTACK_PYTHON_BUILT "the Python module (python.pytest)" "install pybind11-dev python3-dev")
if(ACC_ATTACK_PYTHON_BUILT AND ACC_ATTACK_REQUIRE_ALL)
  execute_process(COMMAND ${ACC_ATTACK_PYTHON_EXECUTABLE} -c "import pytest, pandas, numpy"
                  RESULT_VARIABLE acc_attack_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(acc_attack_pytest_missing)
    set(acc_attack_pytest_ok OFF)
  else()
    set(acc_attack_pytest_ok ON)
  endif()
  accattack_require(acc_attack_pytest_ok "pytest, pandas or numpy for ${ACC_ATTACK_PYTHON_EXECUTABLE} (python.pytest)"
                    "install python3-pytest python3-pandas python3-numpy")
endif()
if(ACC_ATTACK_PYTHON_BUILT)
  add_test(NAME python.pytest
           COMMAND ${ACC_ATTACK_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
    LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ACC_ATTACK_SOURCE_DIR=${PROJECT_SOURCE_DIR};ACC_ATTACK_BINARY=$<TARGET_FILE:acc-attack>")
endif()

