#include "drivers/can/device/BaseController.hpp"

#include <algorithm>

namespace explorb::can {

using canopen::NodeId;

const char* toString(BaseMode m) noexcept {
  switch (m) {
    case BaseMode::Enabling:
      return "enabling";
    case BaseMode::Running:
      return "running";
    case BaseMode::Stopping:
      return "stopping";
    case BaseMode::Latched:
      return "latched";
  }
  return "?";
}

BaseController::BaseController(const BaseControllerOptions& o) noexcept
    : o_(o),
      nodes_{o.leftNode, o.rightNode},
      base_(o.geometry),
      heartbeats_(nodes_, o.heartbeatTimeout),
      drives_{Cia402Drive(o.drive), Cia402Drive(o.drive)},
      restarts_{DriveRestart(o.leftNode, o.setup), DriveRestart(o.rightNode, o.setup)} {}

int BaseController::wheelOf(NodeId node) const noexcept { return node == nodes_[0] ? 0 : node == nodes_[1] ? 1 : -1; }

void BaseController::onFrame(const CanFrame& f, rt::Nanos now) noexcept {
  if (heartbeats_.onFrame(f, now)) return;
  for (DriveRestart& r : restarts_) {
    if (r.onFrame(f)) return;
  }
  if (const auto e = canopen::parseEmergency(f)) {
    const int w = wheelOf(e->node);
    if (w < 0) return;
    WheelState& s = wheels_[static_cast<std::size_t>(w)];
    ++s.emergencies;
    s.lastErrorCode = e->errorCode;
    if (e->errorCode != 0) {  // 0x0000 is "error reset": the drive is recovering, not failing
      s.faulted = true;
      lastEmergency_[static_cast<std::size_t>(w)] = now;
      ++counters_.emergencies;
    }
    return;
  }
  for (std::size_t w = 0; w < 2; ++w) {
    const NodeId node = nodes_[w];
    if (canopen::nodeOf(f, canopen::kTpdo1) == node) {
      if (const auto p = canopen::decodeTpdo1(f, node)) {
        drives_[w].onStatusword(p->statusword);
        wheels_[w].state = drives_[w].state();
        wheels_[w].velocity = p->velocityActual;
      } else {
        ++counters_.malformed;
      }
      return;
    }
    if (canopen::nodeOf(f, canopen::kTpdo2) == node) {
      if (const auto p = canopen::decodeTpdo2(f, node)) {
        wheels_[w].position = p->positionActual;
        freshPosition_[w] = true;
      } else {
        ++counters_.malformed;
      }
      return;
    }
  }
}

void BaseController::clearFaultLatch() noexcept {
  for (Cia402Drive& d : drives_) d.clearFaultLatch();
  restartFailed_ = {};
}

void BaseController::updateBus(BusState bus, rt::Nanos now) noexcept {
  if (bus != BusState::Active && bus != BusState::ErrorWarning) {
    if (!busStop_) ++counters_.busFaults;
    busStop_ = true;
    busGoodSince_ = -rt::kNever;  // not good now
    return;
  }
  if (busGoodSince_ == -rt::kNever) busGoodSince_ = now;
  if (now - busGoodSince_ >= o_.busRecovery) busStop_ = false;
}

void BaseController::watchReboots() noexcept {
  for (std::size_t w = 0; w < 2; ++w) {
    const auto h = heartbeats_.health(nodes_[w]);
    if (!h) continue;
    const bool booted = h->bootUps > bootUps_[w] || h->state == canopen::NmtState::BootUp ||
                        h->state == canopen::NmtState::PreOperational;
    bootUps_[w] = h->bootUps;
    if (h->state == canopen::NmtState::Operational) wasOperational_[w] = true;
    if (!booted || !wasOperational_[w]) continue;  // the start-up's own boot, or one already being served
    wasOperational_[w] = false;
    ++counters_.reboots;
    wheels_[w].faulted = true;
    drives_[w].forget();
    restarts_[w].begin();
  }
}

void BaseController::updateMode(rt::Nanos now) noexcept {
  watchReboots();
  bool trouble = busStop_, latched = false, allEnabled = true;
  for (std::size_t w = 0; w < 2; ++w) {
    const auto h = heartbeats_.health(nodes_[w]);
    const bool alive = h && h->alive;
    if (wheels_[w].alive && !alive) {  // lost just now: this cycle's frames quick-stop the base
      ++counters_.heartbeatLosses;
      if (h) counters_.worstHeartbeatStop = std::max(counters_.worstHeartbeatStop, now - h->lastSeen);
      wheels_[w].faulted = true;
      drives_[w].forget();
    }
    wheels_[w].alive = alive;
    // Back: enabled again (after the fault reset) and quiet for two heartbeat periods, long enough
    // for a drive that really faulted to have reported it (its TPDO1 comes every SYNC).
    if (alive && wheels_[w].faulted && drives_[w].enabled() && now - lastEmergency_[w] > 2 * o_.masterHeartbeatPeriod) {
      wheels_[w].faulted = false;
    }
    trouble = trouble || wheels_[w].faulted || !alive;
    latched = latched || drives_[w].faultLatched() || restartFailed_[w];
    trouble = trouble || restarts_[w].active();
    allEnabled = allEnabled && drives_[w].enabled();
  }
  const BaseMode before = mode_;
  if (latched || held_)
    mode_ = BaseMode::Latched;
  else if (trouble)
    mode_ = BaseMode::Stopping;
  else
    mode_ = allEnabled ? BaseMode::Running : BaseMode::Enabling;
  if (mode_ == BaseMode::Stopping && before != BaseMode::Stopping) ++counters_.quickStops;

  for (std::size_t w = 0; w < 2; ++w) {
    Cia402Drive::Goal g = Cia402Drive::Goal::Enabled;
    if (disabled_)
      g = Cia402Drive::Goal::Disabled;
    else if (mode_ == BaseMode::Latched)
      g = Cia402Drive::Goal::QuickStop;
    // Stopping: the healthy drive holds a quick stop; the faulted one is brought back (reset, enable).
    else if (mode_ == BaseMode::Stopping && !wheels_[w].faulted)
      g = Cia402Drive::Goal::QuickStop;
    drives_[w].setGoal(g);
  }
}

void BaseController::cycle(rt::Nanos now, const VelocityCommand& cmd, FrameBuffer& out, BusState bus) noexcept {
  ++counters_.cycles;
  updateBus(bus, now);
  (void)heartbeats_.poll(now);
  updateMode(now);

  for (std::size_t w = 0; w < 2; ++w) {
    if (restarts_[w].active() && restarts_[w].cycle(now, out) == DriveRestart::Status::Failed) {
      restartFailed_[w] = true;  // held until clearFaultLatch()
      ++counters_.restartFailures;
    }
  }
  const bool fresh = now - cmd.stamp <= o_.commandTimeout;
  if (mode_ == BaseMode::Running && fresh && !disabled_ && !cmd.halt) {
    targets_ = base_.command(cmd.v, cmd.w, rt::toSeconds(o_.cycle));
  } else {
    if (mode_ == BaseMode::Running && !fresh) ++counters_.staleCommands;
    base_.resetRamp();  // zero now: the drives decelerate on their own profile
    targets_ = {};
  }
  const std::int32_t target[2] = {targets_.left, targets_.right};
  for (std::size_t w = 0; w < 2; ++w) {
    const NodeId node = nodes_[w];
    out.push(canopen::encode(node, canopen::Rpdo1{drives_[w].controlword(now), target[w]}));
  }
  out.push(canopen::syncFrame());
  if (now >= nextMasterHeartbeat_) {
    out.push(canopen::heartbeatFrame(o_.masterNode, canopen::NmtState::Operational));
    nextMasterHeartbeat_ = now + o_.masterHeartbeatPeriod;
  }

  if (freshPosition_[0] && freshPosition_[1]) {
    base_.updateOdometry(wheels_[0].position, wheels_[1].position,
                         lastOdometry_ < 0 ? 0.0 : rt::toSeconds(now - lastOdometry_));
    lastOdometry_ = now;
    freshPosition_ = {false, false};
  }
}

}  // namespace explorb::can
