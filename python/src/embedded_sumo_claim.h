#pragma once

#include <mutex>
#include <string>

#include "util/error.h"

namespace accattack {

// libsumo holds one simulation per process: two runs on the embedded SUMO engine at once (two
// accattack.Simulation objects, or accattack.run() while one is open) would share it and read
// each other's vehicles. A run takes this process-wide token for as long as it uses libsumo;
// a second one is refused. The ODE engine shares no state, and engine="traci" talks to a sumo
// process of its own, so only engine="sumo" takes it.
class EmbeddedSumoClaim {
 public:
  // Takes the token for `holder` ("accattack.Simulation('exp.xml')"), or throws InvalidInput
  // naming the one that has it.
  explicit EmbeddedSumoClaim(std::string holder) {
    std::lock_guard<std::mutex> lock(Mutex());
    if (!Holder().empty()) {
      throw InvalidInput("engine=\"sumo\": " + Holder() +
                         " is still running on the embedded SUMO, which holds one simulation per "
                         "process; close() it first, or use engine=\"ode\"");
    }
    Holder() = std::move(holder);
  }
  ~EmbeddedSumoClaim() {
    std::lock_guard<std::mutex> lock(Mutex());
    Holder().clear();
  }
  EmbeddedSumoClaim(const EmbeddedSumoClaim&) = delete;
  EmbeddedSumoClaim& operator=(const EmbeddedSumoClaim&) = delete;

 private:
  static std::mutex& Mutex() {
    static std::mutex m;
    return m;
  }
  static std::string& Holder() {
    static std::string holder;  // empty: free
    return holder;
  }
};

}  // namespace accattack
