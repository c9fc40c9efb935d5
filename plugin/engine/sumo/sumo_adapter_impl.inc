// Implementation of SumoAdapter over the libsumo API. Included by sumo_embedded.cpp (namespace
// libsumo) and sumo_traci.cpp (namespace libtraci): the same source serves both transports.
// Requires: namespace alias `api` for libsumo or libtraci.

namespace accattack {
namespace {

template <class F>
auto Guard(const char* call, const std::string& vehicle, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {  // libsumo::TraCIException, ProcessError, socket errors
    throw SimulationError(std::string("SUMO ") + call +
                          (vehicle.empty() ? "" : " (vehicle '" + vehicle + "')") + ": " +
                          e.what());
  }
}

class ApiAdapter final : public SumoAdapter {
 public:
  explicit ApiAdapter(std::string binary) : binary_(std::move(binary)) {}
  std::string Transport() const override {
#ifdef LIBTRACI
    return "traci";
#else
    return "embedded";
#endif
  }
  ~ApiAdapter() override {
    if (started_) {
      try {
        api::Simulation::close();
      } catch (...) {
      }
    }
  }
  void Start(const std::vector<std::string>& args) override {
    // Without SUMO_HOME, SUMO warns and may try to fetch XML schemas from the web.
    if (std::getenv("SUMO_HOME") == nullptr && std::filesystem::exists("/usr/share/sumo")) {
      ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
    }
    std::vector<std::string> full{binary_};
    // sumo-gui as a TraCI server steps only once its simulation is started (else it waits for
    // the play button), and it closes its window when the client closes.
    if (binary_.size() >= 8 && binary_.compare(binary_.size() - 8, 8, "sumo-gui") == 0) {
      full.insert(full.end(), {"--start", "true", "--quit-on-end", "true"});
    }
    full.insert(full.end(), args.begin(), args.end());
    Guard("start", "", [&] { api::Simulation::start(full); });
    started_ = true;
  }
  void Connect(const std::string& host, int port) override {
#ifdef LIBTRACI
    Guard("connect", "", [&] { api::Simulation::init(port, 60, host); });
    started_ = true;
#else
    (void)host;
    (void)port;
    throw InvalidInput("--connect needs the TraCI transport (--engine traci)");
#endif
  }
  void SetOrder(int order) override {
#ifdef LIBTRACI
    Guard("setOrder", "", [&] { api::Simulation::setOrder(order); });
#else
    (void)order;
    throw InvalidInput("--client-order needs the TraCI transport (--engine traci --connect)");
#endif
  }
  std::vector<std::string> VehicleTypes() override {
    return Guard("VehicleType.getIDList", "", [] { return api::VehicleType::getIDList(); });
  }
  void Step() override {
    Guard("simulationStep", "", [this] {
      // Before the first step (after a client's setOrder, which must come first): its
      // departures are in the first step's results.
      if (!events_subscribed_) SubscribeEvents();
      api::Simulation::step();
    });
  }
  // libtraci 1.15's Simulation::getCollisions returns nothing (libsumo's works), while SUMO
  // counts and lists the colliding vehicles. From that list each collider is paired with its
  // leader when the leader is in the list too (SUMO's collider is the follower); vehicles left
  // over (a collision that is not a rear-end on one lane) are paired in the list's order.
  static std::vector<CollisionEvent> CollisionsFromCollidingIds(double t) {
    std::vector<std::string> ids = api::Simulation::getCollidingVehiclesIDList();
    std::vector<CollisionEvent> out;
    std::vector<bool> used(ids.size(), false);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (used[i]) continue;
      const std::string leader = api::Vehicle::getLeader(ids[i], 0.0).first;
      for (std::size_t j = 0; j < ids.size(); ++j) {
        if (j != i && !used[j] && ids[j] == leader) {
          out.push_back({t, ids[i], leader});
          used[i] = used[j] = true;
          break;
        }
      }
    }
    std::vector<std::string> rest;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!used[i]) rest.push_back(ids[i]);
    }
    for (std::size_t i = 0; i + 1 < rest.size(); i += 2) out.push_back({t, rest[i], rest[i + 1]});
    if (rest.size() % 2 == 1) out.push_back({t, rest.back(), ""});
    return out;
  }
  // The step's events arrive as one subscription (SubscribeEvents): over TraCI they come with
  // the step's answer, with no round trip of their own. The collisions are asked for only
  // when SUMO counts colliding vehicles.
  SumoStepEvents Events() override {
    return Guard("step events", "", [] {
      const libsumo::TraCIResults res = api::Simulation::getSubscriptionResults();
      SumoStepEvents ev;
      ev.departed = StringList(res, libsumo::VAR_DEPARTED_VEHICLES_IDS);
      ev.arrived = StringList(res, libsumo::VAR_ARRIVED_VEHICLES_IDS);
      ev.teleported = StringList(res, libsumo::VAR_TELEPORT_STARTING_VEHICLES_IDS);
      ev.teleport_ended = StringList(res, libsumo::VAR_TELEPORT_ENDING_VEHICLES_IDS);
      const auto n = res.find(libsumo::VAR_COLLIDING_VEHICLES_NUMBER);
      const auto* count = n == res.end() ? nullptr : dynamic_cast<const libsumo::TraCIInt*>(n->second.get());
      if (count == nullptr || count->value > 0) {
        const double t = api::Simulation::getTime();
        for (const auto& c : api::Simulation::getCollisions()) {
          ev.collisions.push_back({t, c.collider, c.victim});
        }
        if (ev.collisions.empty()) ev.collisions = CollisionsFromCollidingIds(t);
      }
      return ev;
    });
  }
  double Time() override { return Guard("getTime", "", [] { return api::Simulation::getTime(); }); }
  std::vector<std::string> VehicleIds() override {
    return Guard("getIDList", "", [] { return api::Vehicle::getIDList(); });
  }
  void Watch(const std::string& id, unsigned what, double leader_range) override {
    std::vector<int> vars{libsumo::VAR_SPEED, libsumo::VAR_ACCELERATION, libsumo::VAR_TIMELOSS};
    if (what & kReadPlace) vars.insert(vars.end(), {libsumo::VAR_LANE_ID, libsumo::VAR_LANEPOSITION});
    if (what & kReadEdge) vars.push_back(libsumo::VAR_ROAD_ID);
    if (what & kReadPosition) vars.push_back(libsumo::VAR_POSITION);
    libsumo::TraCIResults params;
    if (what & kReadLeader) {
      vars.insert(vars.end(), {libsumo::VAR_MINGAP, libsumo::VAR_LEADER});
      params[libsumo::VAR_LEADER] = std::make_shared<libsumo::TraCIDouble>(leader_range);
    }
    Guard("subscribe", id, [&] {
      api::Vehicle::subscribe(id, vars, libsumo::INVALID_DOUBLE_VALUE,
                              libsumo::INVALID_DOUBLE_VALUE, params);
    });
  }
  void FetchSubscriptions() override {
    results_ = Guard("getAllSubscriptionResults", "",
                     [] { return api::Vehicle::getAllSubscriptionResults(); });
    cursor_ = results_.begin();
  }
  void ReadSubscribed(const std::string& id, unsigned what, VehicleState& s,
                      std::string& leader_id) override {
    while (cursor_ != results_.end() && cursor_->first < id) ++cursor_;
    s.present = cursor_ != results_.end() && cursor_->first == id;
    if (!s.present) return;
    const libsumo::TraCIResults& res = cursor_->second;
    s.speed = Double(res, libsumo::VAR_SPEED);
    s.accel = Double(res, libsumo::VAR_ACCELERATION);
    s.time_loss = Double(res, libsumo::VAR_TIMELOSS);
    if (what & kReadPlace) {
      s.lane = res.at(libsumo::VAR_LANE_ID)->getString();
      s.pos = Double(res, libsumo::VAR_LANEPOSITION);
    }
    if (what & kReadEdge) s.edge = res.at(libsumo::VAR_ROAD_ID)->getString();
    if (what & kReadPosition) {
      const auto* p = dynamic_cast<const libsumo::TraCIPosition*>(res.at(libsumo::VAR_POSITION).get());
      s.x = p != nullptr ? p->x : libsumo::INVALID_DOUBLE_VALUE;
      s.y = p != nullptr ? p->y : libsumo::INVALID_DOUBLE_VALUE;
    }
    s.has_leader = false;
    if (what & kReadLeader) {
      const auto* leader =
          dynamic_cast<const libsumo::TraCIRoadPosition*>(res.at(libsumo::VAR_LEADER).get());
      if (leader != nullptr && !leader->edgeID.empty()) {
        s.has_leader = true;
        leader_id = leader->edgeID;  // the leader's id travels in edgeID
        s.spacing = leader->pos + Double(res, libsumo::VAR_MINGAP);
      }
    }
    s.valid = ValidState(s, what);
  }
  void ReadGetters(const std::string& id, unsigned what, double leader_range, double min_gap,
                   VehicleState& s, std::string& leader_id) override {
    Guard("read", id, [&] {
      s.present = true;
      if (what & kReadPlace) s.lane = api::Vehicle::getLaneID(id);
      if (what & kReadEdge) s.edge = api::Vehicle::getRoadID(id);
      if (what & kReadPlace) s.pos = api::Vehicle::getLanePosition(id);
      if (what & kReadPosition) {
        const libsumo::TraCIPosition p = api::Vehicle::getPosition(id);
        s.x = p.x;
        s.y = p.y;
      }
      s.speed = api::Vehicle::getSpeed(id);
      s.accel = api::Vehicle::getAcceleration(id);
      s.time_loss = api::Vehicle::getTimeLoss(id);
      s.has_leader = false;
      if (what & kReadLeader) {
        const auto leader = api::Vehicle::getLeader(id, leader_range);
        if (!leader.first.empty()) {
          s.has_leader = true;
          leader_id = leader.first;
          s.spacing = leader.second + min_gap;
        }
      }
      s.valid = ValidState(s, what);
    });
  }
  double MinGap(const std::string& id) override {
    return Guard("getMinGap", id, [&] { return api::Vehicle::getMinGap(id); });
  }
  bool HasTrafficLights() override {
    return Guard("TrafficLight.getIDCount", "", [] { return api::TrafficLight::getIDCount() > 0; });
  }
  double Speed(const std::string& id) override {
    return Guard("getSpeed", id, [&] { return api::Vehicle::getSpeed(id); });
  }
  std::string TypeOf(const std::string& id) override {
    return Guard("getTypeID", id, [&] { return api::Vehicle::getTypeID(id); });
  }
  void SetType(const std::string& id, const std::string& type) override {
    Guard("setType", id, [&] { api::Vehicle::setType(id, type); });
  }
  double Decel(const std::string& id) override {
    return Guard("getDecel", id, [&] { return api::Vehicle::getDecel(id); });
  }
  double EmergencyDecel(const std::string& id) override {
    return Guard("getEmergencyDecel", id, [&] { return api::Vehicle::getEmergencyDecel(id); });
  }
  double LaneLength(const std::string& lane) override {
    return Guard("Lane.getLength", "", [&] { return api::Lane::getLength(lane); });
  }
  NextSignal NextSignalOf(const std::string& id) override {
    return Guard("getNextTLS", id, [&] {
      NextSignal out;
      const auto next = api::Vehicle::getNextTLS(id);
      if (!next.empty()) {
        out.present = true;
        out.distance = next.front().dist;
        out.state = next.front().state;
      }
      return out;
    });
  }
  double TimeLoss(const std::string& id) override {
    return Guard("getTimeLoss", id, [&] { return api::Vehicle::getTimeLoss(id); });
  }
  void TakeOver(const std::string& id, int speed_mode) override {
    Guard("setSpeedMode", id, [&] { api::Vehicle::setSpeedMode(id, speed_mode); });
  }
  void Release(const std::string& id) override {
    Guard("release", id, [&] {
      api::Vehicle::setSpeed(id, -1.0);
      api::Vehicle::setSpeedMode(id, 31);
    });
  }
  void SetSpeed(const std::string& id, double speed) override {
    Guard("setSpeed", id, [&] { api::Vehicle::setSpeed(id, speed); });
  }
  Rgba Color(const std::string& id) override {
    return Guard("getColor", id, [&] {
      const libsumo::TraCIColor c = api::Vehicle::getColor(id);
      return Rgba{c.r, c.g, c.b, c.a};
    });
  }
  void SetColor(const std::string& id, const Rgba& c) override {
    Guard("setColor", id, [&] { api::Vehicle::setColor(id, libsumo::TraCIColor(c.r, c.g, c.b, c.a)); });
  }
  // The loops' vehicles by subscription too (no round trip per loop and step over TraCI).
  std::vector<std::string> InductionLoops() override {
    return Guard("InductionLoop.getIDList", "", [] {
      std::vector<std::string> loops = api::InductionLoop::getIDList();
      for (const auto& loop : loops) {
        api::InductionLoop::subscribe(loop, {libsumo::LAST_STEP_VEHICLE_ID_LIST});
      }
      return loops;
    });
  }
  std::vector<std::string> InductionLoopVehicles(const std::string& loop) override {
    return Guard("InductionLoop subscription", loop, [&] {
      return StringList(api::InductionLoop::getSubscriptionResults(loop),
                        libsumo::LAST_STEP_VEHICLE_ID_LIST);
    });
  }
  void Close() override {
    if (!started_) return;
    started_ = false;
    Guard("close", "", [] { api::Simulation::close(); });
  }

 private:
  // SUMO reports INVALID_DOUBLE_VALUE (-2^30) for a vehicle that is not on a lane.
  static bool ValidState(const VehicleState& s, unsigned what) {
    const double invalid = libsumo::INVALID_DOUBLE_VALUE;
    const bool place = !(what & kReadPlace) || (!s.lane.empty() && s.pos > invalid / 2);
    return place && s.speed > invalid / 2 && s.accel > invalid / 2 && std::isfinite(s.speed) &&
           std::isfinite(s.accel);
  }
  void SubscribeEvents() {
    const std::vector<int> vars{libsumo::VAR_DEPARTED_VEHICLES_IDS, libsumo::VAR_ARRIVED_VEHICLES_IDS,
                                libsumo::VAR_TELEPORT_STARTING_VEHICLES_IDS,
                                libsumo::VAR_TELEPORT_ENDING_VEHICLES_IDS,
                                libsumo::VAR_COLLIDING_VEHICLES_NUMBER};
    api::Simulation::subscribe(vars);
    events_subscribed_ = true;
  }
  static std::vector<std::string> StringList(const libsumo::TraCIResults& res, int var) {
    const auto it = res.find(var);
    const auto* list = it == res.end() ? nullptr
                                       : dynamic_cast<const libsumo::TraCIStringList*>(it->second.get());
    if (list == nullptr) throw SimulationError("no string list for variable " + std::to_string(var));
    return list->value;
  }
  static double Double(const libsumo::TraCIResults& res, int var) {
    return static_cast<const libsumo::TraCIDouble*>(res.at(var).get())->value;
  }
  std::string binary_;
  bool started_ = false;
  bool events_subscribed_ = false;
  libsumo::SubscriptionResults results_;  // this step's (FetchSubscriptions)
  libsumo::SubscriptionResults::const_iterator cursor_ = results_.end();
};

}  // namespace
}  // namespace accattack
