# Reference ODE engine (issue 4): the single-lane string of seed eq. 2.4-2.5 / 3.2 on Eigen,
# integrated with euler (SUMO's update), rk4 or dopri5. Needs no simulator: part of the core.
target_sources(accattack_core PRIVATE
  ode_scenario.cpp
  string_dynamics.cpp
  integrators.cpp
  ode_engine.cpp
)
