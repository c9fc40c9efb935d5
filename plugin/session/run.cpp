#include "session/run.h"

#include "engine/engine_factory.h"
#include "session/run_session.h"

namespace accattack {

nlohmann::ordered_json RunExperiment(const Experiment& exp, const EngineArgs& engine,
                                     const RunOptions& opt) {
  const std::unique_ptr<Engine> e = MakeEngine(exp, engine);
  RunSession session(exp, opt, *e);
  return session.Run();
}

}  // namespace accattack
