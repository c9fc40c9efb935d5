#include "engine/ode/ode_engine.h"

#include <algorithm>
#include <cmath>

#include "model/validate.h"
#include "util/error.h"

namespace accattack {

void OdeOptions::Validate() const {
  if (dt) RequirePositive("ODE engine", "--dt", *dt);
  if (rtol) {
    if (integrator != Integrator::kDopri5) {
      throw InvalidInput("--rtol " + FormatNumber(*rtol) +
                         ": only --integrator dopri5 has a "
                         "tolerance (" +
                         std::string(ToString(integrator)) + " has a fixed step)");
    }
    RequireInRange("ODE engine", "--rtol", *rtol, 1e-13, 1e-2);
  }
}

namespace {

std::string Num(double x) { return FormatNumber(x); }

// Instants strictly inside (0, end) where a time-only attack schedule switches: the RHS is
// discontinuous there, so rk4 and dopri5 end a step exactly on each.
std::vector<double> Breakpoints(const std::vector<const SensorAttack*>& attacks, double end) {
  constexpr size_t kMaxBreakpoints = 10'000'000;
  std::vector<double> out;
  const auto add = [&](double b) {
    if (b > 0.0 && b < end) out.push_back(b);
    if (out.size() > kMaxBreakpoints) {
      throw InvalidInput("attack schedules switch more than " + std::to_string(kMaxBreakpoints) +
                         " times before t = " + Num(end) + " s");
    }
  };
  for (const SensorAttack* attack : attacks) {
    if (attack == nullptr) continue;
    const TimeWindow& w = attack->window();
    add(w.begin);
    add(w.end);
    if (const auto* p = std::get_if<PeriodicSchedule>(&attack->schedule())) {
      const double stop = std::min(w.end, end);
      for (long m = 0;; ++m) {
        const double on = w.begin + static_cast<double>(m) * p->period;
        if (on >= stop) break;
        add(on);
        add(on + p->duty * p->period);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(),
                        [](double a, double b) { return b - a <= 1e-12 * std::max(1.0, b); }),
            out.end());
  return out;
}

void CheckEulerMatchesSumo(const OdeScenario& sc, double dt) {
  for (const OdeVehicle& veh : sc.vehicles) {
    if (veh.kind != DriverKind::kHuman) continue;
    // MSCFModel_IDM: max(1, int(TS / stepping + 0.5)) internal iterations per step.
    const int iterations = std::max(1, static_cast<int>(dt / veh.idm_stepping_s + 0.5));
    if (iterations != 1) {
      throw InvalidInput(veh.where + ": vehicle '" + veh.id + "': at a step of " + Num(dt) +
                         " s SUMO's IDM takes " + std::to_string(iterations) +
                         " sub-steps (stepping = " + Num(veh.idm_stepping_s) +
                         " s), which --integrator euler does not reproduce; use rk4/dopri5, a "
                         "smaller --dt, or vType stepping >= " +
                         Num(dt / 1.5));
    }
  }
}

void CheckTimeOnlySchedules(const OdeScenario& sc, const std::vector<const SensorAttack*>& attacks,
                            Integrator integrator) {
  for (size_t i = 0; i < sc.vehicles.size(); ++i) {
    if (attacks[i] != nullptr && !attacks[i]->DependsOnTimeOnly()) {
      throw InvalidInput("attack '" + attacks[i]->id() + "' on vehicle '" + sc.vehicles[i].id +
                         "' has a random or triggered schedule, which is switched per step "
                         "(as in SUMO): --integrator " +
                         std::string(ToString(integrator)) +
                         " does not take it, use --integrator euler");
    }
  }
}

// Sensor noise is drawn once per step: only the sampled euler update takes it.
void CheckNoiseIntegrator(const Experiment& exp, Integrator integrator) {
  if (exp.noise.enabled() && integrator != Integrator::kEuler) {
    throw InvalidInput(exp.noise.where + ": sensor noise is drawn once per step, which only "
                       "--integrator euler samples (rk4 and dopri5 integrate a smooth "
                       "right-hand side); use --integrator euler");
  }
}

}  // namespace

OdeEngine::OdeEngine(const Experiment& exp, OdeOptions opt)
    : exp_(exp), opt_(std::move(opt)), dt_(0.0) {
  opt_.Validate();
  dt_ = opt_.dt.value_or(exp.step_length);
  sc_ = LoadOdeScenario(exp);
  if (opt_.integrator == Integrator::kEuler) CheckEulerMatchesSumo(sc_, dt_);
  CheckNoiseIntegrator(exp, opt_.integrator);
  dyn_ = std::make_unique<StringDynamics>(sc_);
  const size_t n = sc_.vehicles.size();
  slot_.assign(n, -1);
  type_.resize(n);
  for (size_t i = 0; i < n; ++i) type_[i] = sc_.vehicles[i].type;
  commanded_.assign(n, 0.0);
  // A human is driven by its IDM until commanded (a <probe>): NaN = not commanded.
  for (size_t i = 0; i < n; ++i) {
    if (sc_.vehicles[i].kind == DriverKind::kHuman) commanded_[i] = NAN;
  }
}

void OdeEngine::Release(int slot) {
  const size_t i = static_cast<size_t>(VehicleOf(slot));
  if (sc_.vehicles[i].kind == DriverKind::kHuman) commanded_[i] = NAN;
}

OdeEngine::~OdeEngine() = default;

ValueRange OdeSamplingStepRange(double end_s) {
  return {std::max(1e-6, end_s / static_cast<double>(kMaxRunSteps)), end_s, false, false, "s"};
}

void OdeEngine::CheckRun(double end) const {
  if (dt_ > end) {
    throw InvalidInput("--dt " + Num(dt_) + " s is longer than the run (" + Num(end) + " s)");
  }
  if (!OdeSamplingStepRange(end).Contains(dt_)) {
    throw InvalidInput("--dt " + Num(dt_) + ": expected " + OdeSamplingStepRange(end).Text() +
                       " (at most 1e9 samples of the run's " + Num(end) + " s)");
  }
}

std::vector<StartDeparture> OdeEngine::StartDepartures() const {
  std::vector<StartDeparture> out;
  for (size_t i = 0; i < sc_.vehicles.size(); ++i) out.push_back({sc_.vehicles[i].id, type_[i]});
  return out;
}

// rk4 and dopri5 end a step on every switch of the attacks the session assigns.
void OdeEngine::PlanAttacks(const std::vector<const SensorAttack*>& attacks, double end) {
  planned_ = true;
  if (opt_.integrator == Integrator::kEuler) return;
  CheckTimeOnlySchedules(sc_, attacks, opt_.integrator);
  breaks_ = Breakpoints(attacks, static_cast<double>(std::lround(end / dt_)) * dt_);
}

void OdeEngine::Start(const std::filesystem::path& sumo_outputs, double end) {
  (void)sumo_outputs;
  steps_ = std::lround(end / dt_);
  const double t_end = static_cast<double>(steps_) * dt_;
  y_ = dyn_->InitialState();
  if (opt_.integrator == Integrator::kEuler) return;
  if (!planned_) throw SimulationError("ODE engine: Start before PlanAttacks (rk4, dopri5)");
  dyn_->Project(0.0, y_, &sides_);
  if (opt_.integrator == Integrator::kRk4) {
    rk4_ = std::make_unique<Rk4>(y_.size());
    return;
  }
  Dopri5Options dp;
  dp.rtol = opt_.rtol.value_or(kDefaultRtol);
  dp.atol = dp.rtol;
  // Never step over a sampling interval: no feature of a speed profile v(t) can hide between
  // two stages. It also keeps the laws' kinks (acceleration saturation, IDM's max(0, .), speed
  // bounds), which the embedded error estimate does not see, inside short steps: with a 1 s
  // cap and rtol 1e-8, Case 3 was 1.5e-4 m/s off a tight reference.
  dp.max_step = dt_;
  dopri_ = std::make_unique<Dopri5>(dp);
  edges_ = {0.0};
  edges_.insert(edges_.end(), breaks_.begin(), breaks_.end());
  edges_.push_back(t_end);
  segment_ = 0;
}

void OdeEngine::Advance() {
  ++k_;
  events_ = EngineEvents{};
  const double t = static_cast<double>(k_) * dt_;
  if (k_ == 0) {
    y_prev_ = y_;
    for (const OdeVehicle& v : sc_.vehicles) events_.departed.push_back(v.id);
  } else if (k_ > steps_) {
    throw SimulationError("ODE engine: advanced past the end of the run (" +
                          std::to_string(steps_) + " steps)");
  } else {
    if (k_ == 1) dyn_->SetStageLaw(law_, slot_);  // every vehicle has its slot since k = 0
    y_prev_ = y_;
    switch (opt_.integrator) {
      case Integrator::kEuler:
        StepEuler();
        break;
      case Integrator::kRk4:
        StepRk4(static_cast<double>(k_ - 1) * dt_, t);
        break;
      case Integrator::kDopri5:
        StepDopri5(t);
        break;
    }
  }
  CheckState(t, y_);
  FindCollisions(t);
}

void OdeEngine::StepEuler() {
  OdeState next(y_.size());
  dyn_->SumoStep(dt_, y_prev_, commanded_, next);
  y_ = std::move(next);
  ++rk4_steps_;
}

void OdeEngine::StepRk4(double ta, double tb) {
  double u = ta;
  auto next_break = std::upper_bound(breaks_.begin(), breaks_.end(), ta + 1e-12 * dt_);
  while (u < tb) {
    double w = tb;
    if (next_break != breaks_.end() && *next_break < tb - 1e-12 * dt_) w = *next_break++;
    const double mid = 0.5 * (u + w);
    rk4_->Step([&](double tt, const OdeState& yy,
                   OdeState& dy) { dyn_->Derivative(tt, mid, yy, sides_, dy); },
               u, w - u, y_);
    dyn_->Project(w, y_, &sides_);
    ++rk4_steps_;
    u = w;
  }
}

void OdeEngine::StepDopri5(double tb) {
  const double eps = 1e-9 * dt_;
  if (k_ == 1) BeginSegment(y_);
  for (;;) {
    if (dense_ready_ && tb <= dopri_->dense().t1() + eps) {
      const Dopri5DenseStep& step = dopri_->dense();
      y_ = tb >= step.t1() - eps ? step.y1() : step.Eval(tb);
      dyn_->Project(tb, y_);
      return;
    }
    if (dopri_->Step([this](double tt, OdeState& yy) { return dyn_->Project(tt, yy, &sides_); })) {
      dense_ready_ = true;
      continue;
    }
    dense_ready_ = false;
    if (++segment_ + 1 >= edges_.size()) {
      throw SimulationError("dopri5 produced " + std::to_string(k_ - 1) + " of " +
                            std::to_string(steps_) + " samples");
    }
    BeginSegment(OdeState(dopri_->y()));
  }
}

void OdeEngine::BeginSegment(const OdeState& y) {
  segment_mid_ = 0.5 * (edges_[segment_] + edges_[segment_ + 1]);
  dopri_->Begin([this](double tt, const OdeState& yy,
                       OdeState& dy) { dyn_->Derivative(tt, segment_mid_, yy, sides_, dy); },
                edges_[segment_], edges_[segment_ + 1], y);
}

void OdeEngine::CheckState(double t, const OdeState& y) const {
  if (!y.allFinite()) {
    throw SimulationError("ODE state is not finite at t = " + Num(t) + " s");
  }
  for (Eigen::Index i = 0; i < dyn_->vehicles(); ++i) {
    if (y[i] > sc_.lane_length_m) {
      throw InvalidInput(sc_.vehicles[i].where + ": vehicle '" + sc_.vehicles[i].id +
                         "' reaches the end of edge '" + sc_.edge_id + "' (" +
                         Num(sc_.lane_length_m) + " m) at t = " + Num(t) +
                         " s; SUMO would remove it, which the ODE engine does not model "
                         "(lengthen the edge or shorten the run with --end)");
    }
  }
}

void OdeEngine::FindCollisions(double t) {
  for (Eigen::Index i = 1; i < dyn_->vehicles(); ++i) {
    if (dyn_->Observe(i, y_).s <= 0.0) {
      events_.collisions.push_back({t, sc_.vehicles[i].id, sc_.vehicles[i - 1].id});
    }
  }
}

Eigen::Index OdeEngine::VehicleOf(int slot) const { return vehicle_[static_cast<size_t>(slot)]; }

void OdeEngine::Admit(int slot, const std::string& id) {
  const auto it = std::find_if(sc_.vehicles.begin(), sc_.vehicles.end(),
                               [&](const OdeVehicle& v) { return v.id == id; });
  const Eigen::Index i = it - sc_.vehicles.begin();
  if (static_cast<size_t>(slot) >= vehicle_.size()) vehicle_.resize(static_cast<size_t>(slot) + 1, -1);
  vehicle_[static_cast<size_t>(slot)] = i;
  slot_[static_cast<size_t>(i)] = slot;
}

// A linear search: the string is short and ids are asked for events and the stepping API only.
std::optional<int> OdeEngine::SlotOf(const std::string& id) const {
  for (size_t i = 0; i < sc_.vehicles.size(); ++i) {
    if (sc_.vehicles[i].id == id && slot_[i] >= 0) return slot_[i];
  }
  return std::nullopt;
}

std::string OdeEngine::TypeOf(int slot) { return type_[static_cast<size_t>(VehicleOf(slot))]; }

void OdeEngine::SetType(int slot, const std::string& type) {
  type_[static_cast<size_t>(VehicleOf(slot))] = type;
}

VehicleLimits OdeEngine::Limits(int slot) {
  const OdeVehicle& v = sc_.vehicles[static_cast<size_t>(VehicleOf(slot))];
  return {v.decel_mps2, v.emergency_decel_mps2};
}

void OdeEngine::Leave(int slot) {
  slot_[static_cast<size_t>(VehicleOf(slot))] = -1;
  vehicle_[static_cast<size_t>(slot)] = -1;
}

void OdeEngine::Read(const std::vector<SlotRead>& requests, std::vector<VehicleState>& states) {
  const Eigen::Index n = dyn_->vehicles();
  for (const SlotRead& r : requests) {
    const Eigen::Index i = VehicleOf(r.slot);
    VehicleState& s = states[static_cast<size_t>(r.slot)];
    s.present = true;
    s.valid = true;
    s.speed = y_[n + i];
    s.accel = k_ == 0 ? 0.0 : (y_[n + i] - y_prev_[n + i]) / dt_;
    s.time_loss = NAN;
    s.lane = sc_.lane_id;
    s.edge = sc_.edge_id;
    s.pos = y_[i];
    if (r.what & kReadPosition) {
      const std::array<double, 2> xy = LanePoint(sc_, s.pos);
      s.x = xy[0];
      s.y = xy[1];
    }
    const Observation truth = dyn_->Observe(i, y_);
    s.has_leader = truth.has_leader;
    s.spacing = truth.s;
    s.leader_speed = truth.has_leader ? y_[n + i - 1] : 0.0;  // Truth(): dv = v_leader - v
    s.leader.reset();
    if (truth.has_leader && slot_[static_cast<size_t>(i - 1)] >= 0) {
      s.leader = slot_[static_cast<size_t>(i - 1)];
    }
    s.to_lane_end = sc_.lane_length_m - s.pos;
  }
}

void OdeEngine::Command(int slot, const SpeedCommand& command) {
  commanded_[static_cast<size_t>(VehicleOf(slot))] = command.speed;
}

OdeRunStats OdeEngine::stats() const {
  OdeRunStats st;
  st.samples = k_ + 1;
  st.end_s = static_cast<double>(std::max(k_, 0L)) * dt_;
  switch (opt_.integrator) {
    case Integrator::kEuler:
      st.steps = rk4_steps_;
      break;
    case Integrator::kRk4:
      st.steps = rk4_steps_;
      st.rhs_evaluations = rk4_ ? rk4_->evaluations() : 0;
      break;
    case Integrator::kDopri5:
      if (dopri_) {
        st.rhs_evaluations = dopri_->stats().evaluations;
        st.steps = dopri_->stats().accepted;
        st.rejected_steps = dopri_->stats().rejected;
      }
      break;
  }
  return st;
}

}  // namespace accattack
