#include "channel/v2v_channel.h"

#include <cmath>

#include "attack/sensor_attack.h"

namespace accattack {

void V2vChannel::Open(int receiver) {
  const auto i = static_cast<size_t>(receiver);
  if (i >= receivers_.size()) receivers_.resize(i + 1);
  receivers_[i] = Receiver{};
}

// The link's radio, wrapped by its message attack if it has one.
std::unique_ptr<LinkStage> V2vChannel::Start(const LinkSpec& spec) {
  auto radio =
      std::make_unique<BeaconLink>(spec.rate_hz, spec.latency_s, spec.noise_mps, spec.loss);
  if (!spec.decorate) return radio;
  return spec.decorate(std::move(radio));
}

int V2vChannel::AddLink(int receiver, LinkSpec spec) {
  Receiver& r = receivers_.at(static_cast<size_t>(receiver));
  ReceivedBeacons rx;
  rx.latency_s = spec.latency_s;
  rx.noise_mps = spec.noise_mps;
  r.received.push_back(std::move(rx));
  // An observer link runs from its declaration; a law's starts at its first sender (StepLink).
  std::unique_ptr<LinkStage> stage = spec.kind == LinkSpec::Kind::kObserver ? Start(spec) : nullptr;
  r.links.push_back({std::move(spec), std::move(stage), 0, std::nullopt});
  return static_cast<int>(r.links.size()) - 1;
}

int V2vChannel::AddLawLink(int receiver, const V2vLinkParams& p, std::uint64_t key,
                           decltype(LinkSpec::decorate) decorate, LinkTopology topology) {
  LinkSpec spec;
  spec.decorate = std::move(decorate);
  spec.kind = LinkSpec::Kind::kLaw;
  spec.topology = topology;
  spec.rate_hz = p.rate_hz;
  spec.latency_s = p.latency_s;
  spec.loss = p.loss;
  spec.timeout_s = p.timeout_s;
  spec.key = key;
  const int i = AddLink(receiver, std::move(spec));
  if (topology == LinkTopology::kPredecessor) receivers_[static_cast<size_t>(receiver)].law = i;
  return i;
}

bool V2vChannel::HasLawLink(int receiver, LinkTopology topology) const {
  const auto i = static_cast<size_t>(receiver);
  if (i >= receivers_.size()) return false;
  for (const Link& l : receivers_[i].links) {
    if (l.spec.kind == LinkSpec::Kind::kLaw && l.spec.topology == topology) return true;
  }
  return false;
}

int V2vChannel::law_link(int receiver) const {
  const auto i = static_cast<size_t>(receiver);
  return i < receivers_.size() ? receivers_[i].law : -1;
}

bool V2vChannel::Listens(int receiver) const {
  const auto i = static_cast<size_t>(receiver);  // a negative one: none
  return i < receivers_.size() && !receivers_[i].links.empty();
}

const LinkSpec& V2vChannel::Spec(int receiver, int link) const {
  return receivers_.at(static_cast<size_t>(receiver)).links.at(static_cast<size_t>(link)).spec;
}

void V2vChannel::Step(int receiver, long k, double t, double dt, const Heard& ahead,
                      const Heard* head) {
  Receiver& r = receivers_[static_cast<size_t>(receiver)];
  Heard none;  // a platoon leader's link without one: no sender, the receiver as `ahead` says
  none.own_speed_mps = ahead.own_speed_mps;
  none.own_pos = ahead.own_pos;
  for (size_t i = 0; i < r.links.size(); ++i) {
    const bool leader_link = r.links[i].spec.kind == LinkSpec::Kind::kLaw &&
                             r.links[i].spec.topology == LinkTopology::kPlatoonLeader;
    StepLink(r, i, k, t, dt, leader_link ? (head != nullptr ? *head : none) : ahead);
  }
}

// `ahead`: the sender this link hears (its topology's).
void V2vChannel::StepLink(Receiver& r, size_t i, long k, double t, double dt, const Heard& ahead) {
  Link& l = r.links[i];
  std::vector<Beacon>& arrived = r.received[i].arrived;
  r.received[i].receiver_pos = ahead.own_pos;
  if (l.spec.kind == LinkSpec::Kind::kObserver) {
    // Every vehicle ahead sends a CAM. Its speed as the receiver's truth frames it, v + dv
    // (bit for bit the crosscheck detector's payload before the channel).
    const double speed = ahead.own_speed_mps + (ahead.speed_mps - ahead.own_speed_mps);
    arrived = l.stage->Update(k, t, dt, ahead.in_range, speed, l.spec.key, ahead.accel_mps2,
                              ahead.pos);
    return;
  }
  // A law's link: a new sender is a new link, nothing of the old one's carries over.
  Source& src = r.sources[Index(l.spec.topology)];
  if (!l.stage || l.epoch != src.epoch) {
    l.stage = Start(l.spec);  // noise_mps is 0 on a law's link
    l.epoch = src.epoch;
    l.newest.reset();
  }
  arrived = l.stage->Update(k, t, dt, ahead.cooperative, ahead.speed_mps, l.spec.key,
                            ahead.accel_mps2, ahead.pos);
  if (!arrived.empty()) l.newest = arrived.back();
  V2vInput in;
  if (l.newest && t - l.newest->sent_s <= l.spec.timeout_s + 1e-9) {
    in.received = true;
    in.leader_speed = l.newest->leader_speed_mps;
    in.leader_accel = l.newest->leader_accel_mps2;
    in.age_s = static_cast<double>(k - l.newest->sent_k) * dt;
  }
  src.law_in = in;
}

void V2vChannel::ApplyValueAttack(int receiver, const SensorAttack& attack,
                                  const AttackClock& clock) {
  Receiver& r = receivers_[static_cast<size_t>(receiver)];
  if (r.law < 0 || !attack.FalsifiesV2v()) return;
  for (Beacon& b : r.received[static_cast<size_t>(r.law)].arrived) {
    const V2vInput f = attack.ApplyV2v({true, b.leader_speed_mps, b.leader_accel_mps2, 0.0}, clock);
    if (std::isfinite(f.leader_speed) && std::isfinite(f.leader_accel)) {
      b.leader_speed_mps = f.leader_speed;
      b.leader_accel_mps2 = f.leader_accel;
    }
  }
}

}  // namespace accattack
