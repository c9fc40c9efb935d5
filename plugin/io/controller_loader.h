#pragma once

#include <pugixml.hpp>

#include "io/experiment.h"
#include "io/xml_file.h"

namespace accattack {

// One <controller id model ...> of an experiment file: its law (OVRV, IDM, ACC, CACC, linear,
// expression), actuator limits, radar range, V2V receiver (CACC, cooperative expression laws)
// and supervisor. Each model allows exactly its own attributes (docs/laws.md lists them with
// units, defaults and ranges); the parameter structs' Validate() refuse values outside their
// documented ranges. `step_length` is the run's step [s] (CACC's per-step gains, SUMO's).
ControllerSpec ReadController(const XmlFile& xml, pugi::xml_node node, double step_length);

}  // namespace accattack
