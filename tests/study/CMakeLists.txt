# Studies (issue 7): sweeps (--jobs, MPI, kill + --resume, failing runs) and optimize.
accattack_add_gtest(study_unit_tests
  SOURCES study_loader_test.cpp optimizer_test.cpp worker_pool_test.cpp
  LABELS unit)
accattack_add_gtest(study_integration_tests
  SOURCES sweep_test.cpp optimize_test.cpp synthesize_test.cpp synthesize_inputs_test.cpp
    resume_inputs_test.cpp synthesize_safety_test.cpp
  LABELS integration)
