# Studies (issue 7): parameter sweeps (forked workers, Open MPI ranks), resumable records, and
# the NLopt search for the most damaging stealthy attack (seed Remark 3.4). Part of the core
# (no simulator types: runs go through a RunFunction the CLI provides).
target_sources(accattack_core PRIVATE
  study.cpp
  sweep.cpp
  worker_pool.cpp
  optimizer.cpp
  dataset.cpp
  synthesis_spec.cpp
  synthesis.cpp
  synthesis_safety.cpp
  input_fingerprint.cpp
)

# Open MPI (Debian openmpi-bin libopenmpi-dev): `mpirun -np N acc-attack sweep ...`.
# FindMPI's C component needs the C language (the project itself is C++ only).
include(CheckLanguage)
check_language(C)
if(CMAKE_C_COMPILER)
  enable_language(C)
  find_package(MPI COMPONENTS C QUIET)
endif()
option(ACC_ATTACK_WITH_MPI "Spread sweeps over MPI ranks (needs libopenmpi-dev)" ${MPI_C_FOUND})
accattack_require(MPI_C_FOUND "Open MPI (sweeps over ranks)" "install libopenmpi-dev openmpi-bin")
accattack_require(ACC_ATTACK_WITH_MPI "MPI (ACC_ATTACK_WITH_MPI=OFF)" "configure with ACC_ATTACK_WITH_MPI=ON")
accattack_require(MPIEXEC_EXECUTABLE "mpirun (the MPI tests)" "install openmpi-bin")
if(ACC_ATTACK_WITH_MPI)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "ACC_ATTACK_WITH_MPI=ON but no MPI was found: install libopenmpi-dev")
  endif()
  target_link_libraries(accattack_core PRIVATE MPI::MPI_C)
  target_sources(accattack_core PRIVATE mpi_gather.cpp)
  set_property(SOURCE worker_pool.cpp mpi_gather.cpp TARGET_DIRECTORY accattack_core APPEND PROPERTY COMPILE_DEFINITIONS ACC_ATTACK_HAVE_MPI=1)
  message(STATUS "acc-attack sweep: MPI ${MPI_C_VERSION} (${MPI_C_LIBRARIES})")
else()
  message(STATUS "acc-attack sweep: without MPI (--jobs only)")
endif()

# NLopt (Debian libnlopt-cxx-dev, C++ API nlopt.hpp): `acc-attack optimize`.
find_package(NLopt CONFIG QUIET)
if(TARGET NLopt::nlopt_cxx)
  set(ACC_ATTACK_NLOPT_TARGET NLopt::nlopt_cxx)
elseif(TARGET NLopt::nlopt)
  set(ACC_ATTACK_NLOPT_TARGET NLopt::nlopt)
endif()
accattack_require(ACC_ATTACK_NLOPT_TARGET "NLopt (optimize, synthesize)" "install libnlopt-cxx-dev")
if(ACC_ATTACK_NLOPT_TARGET)
  target_link_libraries(accattack_core PRIVATE ${ACC_ATTACK_NLOPT_TARGET})
  set_property(SOURCE optimizer.cpp TARGET_DIRECTORY accattack_core APPEND PROPERTY COMPILE_DEFINITIONS ACC_ATTACK_HAVE_NLOPT=1)
  message(STATUS "acc-attack optimize: NLopt ${NLopt_VERSION} (${ACC_ATTACK_NLOPT_TARGET})")
else()
  message(STATUS "acc-attack optimize: NLopt not found (install libnlopt-cxx-dev); optimize will refuse to run")
endif()

list(APPEND ACC_ATTACK_CLI_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/sweep_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/optimize_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/dataset_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/synthesize_command.cpp)
set(ACC_ATTACK_CLI_SOURCES ${ACC_ATTACK_CLI_SOURCES} PARENT_SCOPE)
