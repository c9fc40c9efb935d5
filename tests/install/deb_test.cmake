# cmake -P script of the ctest case install.deb (tests/install/CMakeLists.txt): the .deb a
# Debian user would get (issue 24).
#  1. cpack -G DEB of BUILD_DIR into WORK_DIR/pkg;
#  2. dpkg -x into an empty folder (never installed on the machine): the libraries carry
#     versioned SONAMEs, the docs folder has copyright and changelog.gz;
#  3. the extracted acc-attack runs the extracted paper experiment's Case 3 (finding its
#     libraries and the SUMO module inside the extracted tree) and prints the CLI's ASV;
#  4. lintian reports no error (E:) on the package.
cmake_minimum_required(VERSION 3.25)
foreach(var BUILD_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "deb_test.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/root)

function(run_checked what)
  cmake_parse_arguments(ARG "" "OUTPUT_VARIABLE;WORKING_DIRECTORY" "COMMAND" ${ARGN})
  if(NOT ARG_WORKING_DIRECTORY)
    set(ARG_WORKING_DIRECTORY ${WORK_DIR})
  endif()
  execute_process(COMMAND ${ARG_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err WORKING_DIRECTORY ${ARG_WORKING_DIRECTORY})
  if(NOT rc EQUAL 0)
    string(JOIN " " cmd ${ARG_COMMAND})
    message(FATAL_ERROR "${what} failed (${rc}):\n  ${cmd}\n${out}\n${err}")
  endif()
  if(ARG_OUTPUT_VARIABLE)
    set(${ARG_OUTPUT_VARIABLE} "${out}${err}" PARENT_SCOPE)
  endif()
endfunction()

# 1. The package.
run_checked("cpack" COMMAND cpack -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${WORK_DIR}/pkg)
file(GLOB debs ${WORK_DIR}/pkg/*.deb)
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${WORK_DIR}/pkg, found ${n}: ${debs}")
endif()

# 2. Extracted, not installed.
set(root ${WORK_DIR}/root)
run_checked("dpkg -x" COMMAND dpkg -x ${debs} ${root})
foreach(lib core sumo)
  set(file ${root}/usr/lib/libaccattack_${lib}.so.0)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "the .deb has no ${file}")
  endif()
  run_checked("readelf -d" COMMAND readelf -d ${file} OUTPUT_VARIABLE dynamic)
  if(NOT dynamic MATCHES "Library soname: \\[libaccattack_${lib}\\.so\\.0\\]")
    message(FATAL_ERROR "${file}: no SONAME libaccattack_${lib}.so.0 in\n${dynamic}")
  endif()
endforeach()
foreach(doc copyright changelog.gz)
  if(NOT EXISTS ${root}/usr/share/doc/acc-attack/${doc})
    message(FATAL_ERROR "the .deb has no /usr/share/doc/acc-attack/${doc}")
  endif()
endforeach()

# 3. The extracted tool runs the extracted paper experiment (no environment pointing back into
#    the build tree).
set(paper ${root}/usr/share/acc-attack/scenarios/paper)
run_checked("the extracted acc-attack"
  COMMAND ${CMAKE_COMMAND} -E env --unset=ACC_ATTACK_SUMO_MODULE --unset=LD_LIBRARY_PATH
          ${root}/usr/bin/acc-attack run ${paper}/experiment.xml --attacks ${paper}/attacks/case3.xml
          --out ${WORK_DIR}/case3 --no-progress
  OUTPUT_VARIABLE run_out)
if(NOT run_out MATCHES "asv_mps=4\\.44058221574")
  message(FATAL_ERROR "the extracted acc-attack did not reproduce Case 3 (ASV 4.4405822157):\n${run_out}")
endif()

# 4. lintian (Debian package lintian): no error.
find_program(LINTIAN lintian)
if(NOT LINTIAN)
  message(FATAL_ERROR "lintian not found (Debian package lintian; tools/install-deps.sh installs it)")
endif()
execute_process(COMMAND ${LINTIAN} ${debs} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCHALL "(^|\n)E: [^\n]*" errors "${out}")
if(errors)
  message(FATAL_ERROR "lintian reports errors on the .deb:\n${out}")
endif()
message(STATUS "lintian: no error (${out})")
