// Implementation of SumoAdapter over the libsumo API. Included by sumo_embedded.cpp (namespace
// libsumo) and later by a libtraci translation unit: the same source serves both transports.
// Requires: namespace alias `api` for libsumo or libtraci, and kAdapterName.

namespace accattack {
namespace {

template <class F>
auto Guard(const char* call, const std::string& vehicle, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const libsumo::TraCIException& e) {
    throw SimulationError(std::string("SUMO ") + call +
                          (vehicle.empty() ? "" : " (vehicle '" + vehicle + "')") + ": " +
                          e.what());
  } catch (const std::exception& e) {
    throw SimulationError(std::string("SUMO ") + call +
                          (vehicle.empty() ? "" : " (vehicle '" + vehicle + "')") + ": " +
                          e.what());
  }
}

class ApiAdapter final : public SumoAdapter {
 public:
  ~ApiAdapter() override {
    if (started_) {
      try {
        api::Simulation::close();
      } catch (...) {
      }
    }
  }
  void Start(const std::vector<std::string>& args) override {
    std::vector<std::string> full{"sumo"};
    full.insert(full.end(), args.begin(), args.end());
    Guard("start", "", [&] { api::Simulation::start(full); });
    started_ = true;
  }
  void Step() override { Guard("simulationStep", "", [] { api::Simulation::step(); }); }
  double Time() override { return Guard("getTime", "", [] { return api::Simulation::getTime(); }); }
  std::vector<std::string> VehicleIds() override {
    return Guard("getIDList", "", [] { return api::Vehicle::getIDList(); });
  }
  SumoVehicleState Read(const std::string& id, double leader_range) override {
    return Guard("read", id, [&] {
      SumoVehicleState s;
      s.id = id;
      s.lane = api::Vehicle::getLaneID(id);
      s.pos = api::Vehicle::getLanePosition(id);
      s.speed = api::Vehicle::getSpeed(id);
      s.accel = api::Vehicle::getAcceleration(id);
      const auto leader = api::Vehicle::getLeader(id, leader_range);
      if (!leader.first.empty()) {
        s.has_leader = true;
        s.leader = leader.first;
        s.spacing = leader.second + api::Vehicle::getMinGap(id);
        s.leader_speed = api::Vehicle::getSpeed(leader.first);
      }
      return s;
    });
  }
  void TakeOver(const std::string& id, int speed_mode) override {
    Guard("setSpeedMode", id, [&] { api::Vehicle::setSpeedMode(id, speed_mode); });
  }
  void SetSpeed(const std::string& id, double speed) override {
    Guard("setSpeed", id, [&] { api::Vehicle::setSpeed(id, speed); });
  }
  std::vector<CollisionEvent> Collisions() override {
    return Guard("getCollisions", "", [] {
      std::vector<CollisionEvent> out;
      const double t = api::Simulation::getTime();
      for (const auto& c : api::Simulation::getCollisions()) out.push_back({t, c.collider, c.victim});
      return out;
    });
  }
  void Close() override {
    if (!started_) return;
    started_ = false;
    Guard("close", "", [] { api::Simulation::close(); });
  }

 private:
  bool started_ = false;
};

}  // namespace
}  // namespace accattack
