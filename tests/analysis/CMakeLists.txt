# Stealth analysis (issue 3). Unit tests need no SUMO (`acc-attack check` runs without it).
accattack_add_gtest(analysis_tests
  SOURCES
    derivative_test.cpp
    stealth_set_test.cpp
    linearization_test.cpp
    string_stability_test.cpp
    measured_stealth_test.cpp
    check_cli_test.cpp
    channel_verdict_test.cpp
    profile_check_test.cpp
    open_law_test.cpp
    platoon_string_test.cpp
  LABELS unit)

if(ACC_ATTACK_WITH_SUMO)
  # summary.json's "stealth" object on real embedded SUMO runs of the paper's cases.
  accattack_add_gtest(analysis_integration_tests
    SOURCES stealth_run_test.cpp schedule_run_test.cpp
    LIBS accattack::sumo
    LABELS integration)
endif()
