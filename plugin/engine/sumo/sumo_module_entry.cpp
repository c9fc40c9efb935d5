// The SUMO engine module's entry point (see engine/sumo_module.h).
#include "engine/sumo/sumo_adapter.h"
#include "engine/sumo_engine.h"
#include "engine/sumo_module.h"

extern "C" const accattack::SumoModule* accattack_sumo_module() {
  static const accattack::SumoModule module{
      &accattack::MakeEmbeddedSumo,
      [](const std::string& binary) { return accattack::MakeTraciSumo(binary); },
      &accattack::RunOnSumo};
  return &module;
}
