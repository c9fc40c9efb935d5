# accattack::core: models, attacks, metrics, I/O. No simulator types.
# Shared, so the executable and the dlopen'ed SUMO module share one copy of the core (types,
# exceptions, registries).
add_library(accattack_core SHARED
  util/error.cpp
  util/file_status.cpp
  util/interrupt.cpp
  util/seeded_hash.cpp
  util/text.cpp
  util/csv.cpp
  util/formula.cpp
  model/validate.cpp
  model/ovrv.cpp
  model/idm.cpp
  model/sumo_acc.cpp
  model/sumo_cacc.cpp
  model/sumo_safe_speed.cpp
  model/linear.cpp
  model/plexe_acc.cpp
  model/ploeg.cpp
  model/car_following.cpp
  model/law_registry.cpp
  model/actuator.cpp
  model/acc_controller.cpp
  model/junction.cpp
  channel/beacon.cpp
  channel/v2v_channel.cpp
  channel/message_stage.cpp
  detect/detector.cpp
  detect/detection.cpp
  detect/plausibility.cpp
  attack/profile.cpp
  attack/expression.cpp
  attack/expression_derivative.cpp
  attack/sensor_attack.cpp
  attack/beacon_story.cpp
  attack/activation.cpp
  pipeline/sensor.cpp
  pipeline/vehicle_pipeline.cpp
  pipeline/fallback.cpp
  pipeline/dead_reckoning.cpp
  pipeline/mitigation.cpp
  metrics/metrics.cpp
  metrics/safety.cpp
  io/xml_file.cpp
  io/attack_loader.cpp
  io/sumo_scenario.cpp
  io/ssm_output.cpp
  io/controller_loader.cpp
  io/experiment.cpp
  io/run_dir.cpp
  io/out_dir.cpp
  engine/sumo_module.cpp
  engine/engine_args.cpp
  engine/engine_factory.cpp
  session/run_options.cpp
  session/recorder.cpp
  session/summary.cpp
  session/safety_summary.cpp
  session/run_session.cpp
  session/acc_stage.cpp
  session/staged_output.cpp
  session/summary_sink.cpp
  session/progress_sink.cpp
  session/mark_sink.cpp
  session/mitigation_stage.cpp
  session/run.cpp
  report/run_table.cpp
  report/run_data.cpp
  report/figures.cpp
  report/report.cpp
  report/safety_section.cpp
  report/roc.cpp
)
# One file pair per law (docs/extending.md "Adding a law"): a new law's source is picked up here.
file(GLOB accattack_law_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/laws/*.cpp)
target_sources(accattack_core PRIVATE ${accattack_law_sources})
add_library(accattack::core ALIAS accattack_core)
# Headers are included as "model/ovrv.h" (relative to plugin/). Installed, they sit under
# include/accattack/ (cmake/AccAttackInstall.cmake), so consumers get both include/ (for
# <accattack/accattack.h>) and include/accattack/ (for the headers' own includes).
target_include_directories(accattack_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/accattack>)
target_compile_features(accattack_core PUBLIC cxx_std_20)
target_compile_definitions(accattack_core PUBLIC ACC_ATTACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(accattack_core
  PUBLIC Eigen3::Eigen pugixml::pugixml nlohmann_json::nlohmann_json
  PRIVATE muparser::muparser PkgConfig::GINAC ZLIB::ZLIB ${CMAKE_DL_LIBS})
# Versioned SONAMEs: libaccattack_core.so.0 (0.x: a minor release may change the ABI, so the
# SONAME follows the major version only while it is 0 and every minor bumps PROJECT_VERSION).
set_target_properties(accattack_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  EXPORT_NAME core VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
accattack_set_warnings(accattack_core)
if(ACC_ATTACK_WITH_SUMO)
  target_compile_definitions(accattack_core PRIVATE ACC_ATTACK_HAVE_SUMO=1)
endif()

if(ACC_ATTACK_WITH_SUMO)
  # accattack::sumo: the thin SUMO adapter (the only code that includes libsumo) + engine loop.
  # Built as a shared library that the CLI loads with dlopen (engine/sumo_module.h) and tests
  # link directly; it sits next to the acc-attack executable.
  add_library(accattack_sumo SHARED
    engine/sumo/sumo_embedded.cpp
    engine/sumo/sumo_traci.cpp
    engine/sumo/sumo_module_entry.cpp
    engine/sumo/sumo_engine.cpp
  )
  # Installed next to libaccattack_core.so: a program linking it finds the core through $ORIGIN.
  set_target_properties(accattack_sumo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
    EXPORT_NAME sumo INSTALL_RPATH "$ORIGIN" VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
  # The core dlopen()s the module by its SONAME (the file a runtime package ships).
  target_compile_definitions(accattack_core PRIVATE
    ACC_ATTACK_SUMO_MODULE_FILE="$<TARGET_SONAME_FILE_NAME:accattack_sumo>")
  add_library(accattack::sumo ALIAS accattack_sumo)
  target_link_libraries(accattack_sumo PUBLIC accattack::core PRIVATE SUMO::libsumocpp SUMO::libtracicpp)
  accattack_set_warnings(accattack_sumo)
endif()

# The CLI's sources; optional components append their subcommands to this list.
set(ACC_ATTACK_CLI_SOURCES cli/main.cpp cli/engine_options.cpp cli/run_command.cpp cli/table_command.cpp
    cli/plot_command.cpp cli/reproduce_command.cpp cli/reproduce_mitigation.cpp cli/reproduce_laws.cpp
    cli/reproduce_safety.cpp cli/reproduce_platoon.cpp cli/reproduce_platoon_measure.cpp
    cli/roc_command.cpp)

# Optional components, each owning its folder and CMakeLists.txt. A component adds its
# library sources with target_sources(accattack_core ...) or its own target, and CLI sources
# with list(APPEND ACC_ATTACK_CLI_SOURCES ...) + set(... PARENT_SCOPE).
foreach(component analysis engine/ode study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

add_executable(acc-attack ${ACC_ATTACK_CLI_SOURCES})
target_link_libraries(acc-attack PRIVATE accattack::core CLI11::CLI11)
if(ACC_ATTACK_WITH_SUMO)
  # Not linked: loaded on first use (engine/sumo_module.h). Built with the executable.
  add_dependencies(acc-attack accattack_sumo)
  target_compile_definitions(acc-attack PRIVATE ACC_ATTACK_HAVE_SUMO=1)
endif()
# Installed in bin/, it finds libaccattack_core.so in lib/ through its RUNPATH (relative, so the
# prefix can move: cmake --install --prefix, the .deb).
file(RELATIVE_PATH ACC_ATTACK_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(acc-attack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/${ACC_ATTACK_BIN_TO_LIB}")
accattack_set_warnings(acc-attack)
