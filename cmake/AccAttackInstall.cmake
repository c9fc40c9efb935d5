# Installation and packaging (issue 15): `cmake --install build --prefix P` and
# `cpack -G DEB` in build/ (docs/embedding.md).
#
#   P/bin/acc-attack                       RUNPATH $ORIGIN/../lib
#   P/lib/libaccattack_core.so.0.1.0       accattack::core (SONAME libaccattack_core.so.0)
#   P/lib/libaccattack_sumo.so.0.1.0       accattack::sumo (SONAME libaccattack_sumo.so.0); the
#                                          core dlopen()s it by its SONAME (.so links: linking)
#   P/include/accattack/accattack.h        umbrella header (plugin/accattack.h)
#   P/include/accattack/<dir>/*.h          the library headers, folders as in plugin/
#   P/lib/cmake/accattack/                 find_package(accattack CONFIG)
#   P/share/acc-attack/scenarios/          the example scenarios (paper, freeway, grid, a10kw)
include(CMakePackageConfigHelpers)

set(ACC_ATTACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/accattack)

set(_accattack_targets accattack_core)
if(TARGET accattack_sumo)
  list(APPEND _accattack_targets accattack_sumo)
endif()
install(TARGETS ${_accattack_targets} EXPORT accattackTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS acc-attack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The library's headers (the CLI's own, plugin/cli/, are not part of it; nor is the SUMO
# adapter's implementation include sumo_adapter_impl.inc).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plugin/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/accattack
  FILES_MATCHING PATTERN "*.h"
  PATTERN "cli" EXCLUDE)

install(EXPORT accattackTargets NAMESPACE accattack:: DESTINATION ${ACC_ATTACK_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/accattackConfig.cmake.in
  ${PROJECT_BINARY_DIR}/accattackConfig.cmake
  INSTALL_DESTINATION ${ACC_ATTACK_CMAKE_DIR})
# 0.x: a minor release may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/accattackConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/accattackConfig.cmake
              ${PROJECT_BINARY_DIR}/accattackConfigVersion.cmake
  DESTINATION ${ACC_ATTACK_CMAKE_DIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/acc-attack)

# What a Debian package carries in /usr/share/doc/<package>: the copyright file and a changelog
# (a native package's changelog.gz, compressed with gzip -9n as Debian policy asks).
set(ACC_ATTACK_DEB_MAINTAINER "acc-attack developers <acc-attack@example.org>" CACHE STRING
    "Maintainer of the .deb (name <address>), for cpack -G DEB")
string(TIMESTAMP ACC_ATTACK_DEB_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
configure_file(${PROJECT_SOURCE_DIR}/cmake/debian/changelog.in ${PROJECT_BINARY_DIR}/debian/changelog
               @ONLY)
execute_process(COMMAND gzip -9n -c ${PROJECT_BINARY_DIR}/debian/changelog
                OUTPUT_FILE ${PROJECT_BINARY_DIR}/debian/changelog.gz RESULT_VARIABLE _gzip_rc)
if(_gzip_rc EQUAL 0)
  install(FILES ${PROJECT_BINARY_DIR}/debian/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/acc-attack)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/cmake/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/acc-attack)

# cpack -G DEB (in the build folder): acc-attack_<version>_<arch>.deb, installing under /usr.
set(CPACK_PACKAGE_NAME acc-attack)
set(CPACK_PACKAGE_VENDOR "acc-attack")
set(CPACK_PACKAGE_CONTACT "${ACC_ATTACK_DEB_MAINTAINER}")
set(CPACK_STRIP_FILES ON)
# The shared libraries in /usr/lib: ldconfig runs through dpkg's trigger.
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/cmake/debian/triggers)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "The acc-attack command line tool (runs, stealth check, sweeps, optimisation,\n"
  "the report of the paper's experiment on embedded SUMO), its libraries\n"
  "libaccattack_core and libaccattack_sumo with their headers and CMake package\n"
  "(find_package(accattack CONFIG)), and the example scenarios in\n"
  "/usr/share/acc-attack/scenarios.")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends: dpkg-shlibdeps (Debian package dpkg-dev) derives the runtime libraries' packages
# from the installed binaries (libc6, libstdc++6, libgcc-s1, libmuparser2v5, libpugixml1v5,
# zlib1g, libnlopt0, libopenmpi3, libginac11 on Debian 12). It skips libsumocpp.so and libtracicpp.so (the
# package sumo ships them with unversioned SONAMEs, "can't extract name and version"), so sumo is
# named here, pinned to the SUMO release the module was built against (1.15 on Debian 12).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# DEBIAN/shlibs for the two versioned libraries (what dpkg-shlibdeps of a package built against
# them reads).
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")
if(ACC_ATTACK_WITH_SUMO)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "sumo (>= 1.15), sumo (<< 1.16)")
endif()
# Figures (plot, reproduce); the headers' dependencies, for programs built against the package.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox | gnuplot, libeigen3-dev, libpugixml-dev, nlohmann-json3-dev, python3 (>= 3.11), python3 (<< 3.12), python3-pandas")
include(CPack)
