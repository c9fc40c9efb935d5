# cmake -P script of the ctest case install.consumer (tests/install/CMakeLists.txt):
#  1. cmake --install BUILD_DIR --prefix WORK_DIR/prefix, and the files docs/embedding.md lists;
#  2. the exported CMake files name nothing in the source or build tree, and the installed
#     binaries find their libraries relative to themselves (RUNPATH);
#  3. configures, builds and runs CONSUMER_DIR against the prefix (find_package(accattack CONFIG),
#     accattack::core, <accattack/accattack.h>, OvrvAccel);
#  4. with SUMO: the installed acc-attack runs the installed paper experiment (the SUMO module
#     found from bin/ through ../lib, no ACC_ATTACK_SUMO_MODULE); a copy of it in a folder with
#     no ../lib finds the module next to the libaccattack_core.so it loaded.
cmake_minimum_required(VERSION 3.25)

foreach(var BUILD_DIR SOURCE_DIR CONSUMER_DIR WORK_DIR LIBDIR BINDIR INCLUDEDIR DATADIR GENERATOR
            CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# Runs a command; fails the test with its output unless it exits 0. OUTPUT_VARIABLE <var>
# returns stdout.
function(run_checked what)
  cmake_parse_arguments(ARG "" "OUTPUT_VARIABLE" "COMMAND" ${ARGN})
  execute_process(COMMAND ${ARG_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(JOIN " " cmd ${ARG_COMMAND})
    message(FATAL_ERROR "${what} failed (${rc}):\n  ${cmd}\n${out}\n${err}")
  endif()
  if(ARG_OUTPUT_VARIABLE)
    set(${ARG_OUTPUT_VARIABLE} "${out}" PARENT_SCOPE)
  endif()
endfunction()

# 1. Install.
run_checked("cmake --install" COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(expected
  ${BINDIR}/acc-attack
  ${LIBDIR}/libaccattack_core.so
  ${INCLUDEDIR}/accattack/accattack.h
  ${INCLUDEDIR}/accattack/model/ovrv.h
  ${INCLUDEDIR}/accattack/check/check.h
  ${INCLUDEDIR}/accattack/engine/sumo_module.h
  ${LIBDIR}/cmake/accattack/accattackConfig.cmake
  ${LIBDIR}/cmake/accattack/accattackConfigVersion.cmake
  ${LIBDIR}/cmake/accattack/accattackTargets.cmake
  ${DATADIR}/acc-attack/scenarios/paper/experiment.xml)
if(WITH_SUMO)
  list(APPEND expected ${LIBDIR}/libaccattack_sumo.so)
endif()
foreach(f IN LISTS expected)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
foreach(f ${INCLUDEDIR}/accattack/cli/commands.h ${INCLUDEDIR}/accattack/engine/sumo/sumo_adapter_impl.inc)
  if(EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed but not public: ${prefix}/${f}")
  endif()
endforeach()

# 2. Relocatable: no path into the trees the package was built from.
file(GLOB target_files ${prefix}/${LIBDIR}/cmake/accattack/*.cmake)
foreach(f IN LISTS target_files)
  file(READ ${f} text)
  foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} names the tree ${tree}")
    endif()
  endforeach()
endforeach()
file(READ ${prefix}/${LIBDIR}/cmake/accattack/accattackTargets.cmake targets)
if(WITH_SUMO AND NOT targets MATCHES "add_library\\(accattack::sumo SHARED IMPORTED\\)")
  message(FATAL_ERROR "accattackTargets.cmake defines no accattack::sumo")
endif()
file(RELATIVE_PATH bin_to_lib /${BINDIR} /${LIBDIR})
file(READ_ELF ${prefix}/${BINDIR}/acc-attack RUNPATH runpath)
if(NOT runpath STREQUAL "$ORIGIN/${bin_to_lib}")
  message(FATAL_ERROR "installed acc-attack has RUNPATH '${runpath}', expected '$ORIGIN/${bin_to_lib}'")
endif()

# 3. The consumer.
set(consumer_build ${WORK_DIR}/consumer-build)
set(configure ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
if(CXX_FLAGS)
  list(APPEND configure "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}")
endif()
run_checked("configuring the consumer" COMMAND ${configure})
file(STRINGS ${consumer_build}/CMakeCache.txt found REGEX "^accattack_DIR:")
if(NOT found STREQUAL "accattack_DIR:PATH=${prefix}/${LIBDIR}/cmake/accattack")
  message(FATAL_ERROR "the consumer found another accattack: ${found}")
endif()
run_checked("building the consumer" COMMAND ${CMAKE_COMMAND} --build ${consumer_build})
run_checked("running the consumer" COMMAND ${consumer_build}/consumer OUTPUT_VARIABLE out)
message(STATUS "consumer: ${out}")
if(NOT out MATCHES "OVRV a = -0\\.0442 m/s\\^2")
  message(FATAL_ERROR "unexpected consumer output: ${out}")
endif()

# 4. The installed CLI on the installed paper experiment.
if(WITH_SUMO)
  file(READ_ELF ${prefix}/${LIBDIR}/libaccattack_sumo.so RUNPATH runpath)
  if(NOT runpath STREQUAL "$ORIGIN")
    message(FATAL_ERROR "installed libaccattack_sumo.so has RUNPATH '${runpath}', expected '$ORIGIN'")
  endif()
  run_checked("the installed acc-attack run"
    COMMAND ${CMAKE_COMMAND} -E env --unset=ACC_ATTACK_SUMO_MODULE
      ${prefix}/${BINDIR}/acc-attack run
      ${prefix}/${DATADIR}/acc-attack/scenarios/paper/experiment.xml --out ${WORK_DIR}/run
    OUTPUT_VARIABLE out)
  message(STATUS "acc-attack run: ${out}")
  if(NOT EXISTS ${WORK_DIR}/run/summary.json OR NOT out MATCHES "collisions=0")
    message(FATAL_ERROR "the installed acc-attack run wrote no summary.json: ${out}")
  endif()

  # Elsewhere (no libaccattack_sumo.so beside it or in ../lib): next to the loaded core.
  file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere/bin)
  file(COPY ${prefix}/${BINDIR}/acc-attack DESTINATION ${WORK_DIR}/elsewhere/bin)
  run_checked("acc-attack outside the prefix"
    COMMAND ${CMAKE_COMMAND} -E env --unset=ACC_ATTACK_SUMO_MODULE
      LD_LIBRARY_PATH=${prefix}/${LIBDIR}
      ${WORK_DIR}/elsewhere/bin/acc-attack run
      ${prefix}/${DATADIR}/acc-attack/scenarios/paper/experiment.xml --out ${WORK_DIR}/run2
    OUTPUT_VARIABLE out)
  if(NOT EXISTS ${WORK_DIR}/run2/summary.json)
    message(FATAL_ERROR "acc-attack outside the prefix wrote no summary.json: ${out}")
  endif()
endif()

# 5. With the Python module: it is installed under LIBDIR/python3/dist-packages and, imported
#    from there, runs the installed paper experiment (its libraries found through RUNPATH).
if(DEFINED PYTHON AND NOT PYTHON STREQUAL "")
  set(site ${prefix}/${LIBDIR}/python3/dist-packages)
  foreach(f accattack/__init__.py)
    if(NOT EXISTS ${site}/${f})
      message(FATAL_ERROR "not installed: ${site}/${f}")
    endif()
  endforeach()
  set(engine ode)
  if(WITH_SUMO)
    set(engine sumo)
  endif()
  # (A script file: the semicolons of a one-liner would split CMake's argument list.)
  file(WRITE ${WORK_DIR}/installed_python.py
"import sys
import accattack
assert accattack.__file__.startswith(sys.argv[1]), accattack.__file__
r = accattack.run(sys.argv[2], engine=sys.argv[3])
print('complete', r.summary['complete'], len(r.trajectories))
")
  run_checked("the installed Python module"
    COMMAND ${CMAKE_COMMAND} -E env --unset=ACC_ATTACK_SUMO_MODULE PYTHONPATH=${site}
            ${PYTHON} ${WORK_DIR}/installed_python.py
            ${site} ${prefix}/${DATADIR}/acc-attack/scenarios/paper/experiment.xml ${engine}
    OUTPUT_VARIABLE out)
  if(NOT out MATCHES "complete True 20010")
    message(FATAL_ERROR "the installed Python module's run: ${out}")
  endif()
endif()

