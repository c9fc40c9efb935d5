#pragma once

#include <CLI/CLI.hpp>

#include "engine/engine_args.h"

namespace accattack::cli {

using accattack::EngineArgs;

// Adds --engine, --integrator, --dt, --rtol, --gui, --connect, --client-order,
// --sumo-warnings, --read.
void AddEngineOptions(CLI::App* cmd, EngineArgs& args);

}  // namespace accattack::cli
