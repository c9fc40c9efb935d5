# Installation (issue 15): `cmake --install` of this build into a fresh prefix, a consumer
# project built against it with find_package(accattack CONFIG) (tests/install/consumer, the
# example of docs/embedding.md), and the installed CLI running the paper experiment from the
# installed scenarios. Needs the whole build (ctest runs after it).
set(_consumer_flags ${ACC_ATTACK_SANITIZER_FLAGS})
if(ACC_ATTACK_FUZZ)
  list(APPEND _consumer_flags -fsanitize=fuzzer-no-link)
endif()
string(JOIN " " _consumer_flags ${_consumer_flags})
if(ACC_ATTACK_WITH_SUMO)
  set(_with_sumo ON)
else()
  set(_with_sumo OFF)
endif()

add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DBINDIR=${CMAKE_INSTALL_BINDIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DDATADIR=${CMAKE_INSTALL_DATADIR}
    -DWITH_SUMO=${_with_sumo}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${_consumer_flags}"
    "-DPYTHON=${ACC_ATTACK_PYTHON_EXECUTABLE}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 180)

# The .deb (issue 24): cpack, dpkg -x into an empty folder, the extracted tool runs the paper's
# Case 3, lintian reports no error. Never installs anything on the machine.
if(ACC_ATTACK_WITH_SUMO)
  add_test(NAME install.deb
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/deb-work -P ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.cmake)
  set_tests_properties(install.deb PROPERTIES LABELS install TIMEOUT 600 RUN_SERIAL TRUE)
endif()
