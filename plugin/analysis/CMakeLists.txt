# Stealth analysis (issue 3): set membership (seed eq. 3.19, 3.24), equilibrium shift, linear
# and string stability under attack, and the per-run stealth measurement of summary.json.
# Part of accattack::core (no simulator types); `acc-attack check` needs no SUMO.
target_sources(accattack_core PRIVATE
  derivative.cpp
  stealth_set.cpp
  linearization.cpp
  string_stability.cpp
  ../check/check.cpp
  ../check/channel_verdict.cpp
  ../check/vehicle_string.cpp
  measured_stealth.cpp
)

list(APPEND ACC_ATTACK_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../cli/check_command.cpp)
set(ACC_ATTACK_CLI_SOURCES ${ACC_ATTACK_CLI_SOURCES} PARENT_SCOPE)
