#include "firmware_app/tasks/NavigationTask.hpp"

#include <cmath>

namespace explorb::app {

const char* toString(MissionEnd e) noexcept {
  switch (e) {
    case MissionEnd::None:
      return "none";
    case MissionEnd::RouteDone:
      return "route_done";
    case MissionEnd::TrackingLost:
      return "tracking_lost";
    case MissionEnd::SimulatorLost:
      return "simulator_lost";
    case MissionEnd::Stopped:
      return "stopped";
  }
  return "?";
}

void NavigationTask::finish(MissionEnd why) noexcept {
  if (ended() == MissionEnd::None) end_.store(static_cast<std::uint8_t>(why), std::memory_order_release);
}

mapping::Velocity NavigationTask::lookAround(rt::Nanos now) noexcept {
  const bool ok = havePose_ && pose_.state == static_cast<int>(slam::TrackingState::Ok);
  can::Odometry o0, o;
  if (ok) {
    initialised_ = true;
    if (odometry_.at(pose_.stamp, o)) {
      o0 = odometry_.first().odometry;
      // The start pose moved by the odometry from the first sample (standing still) to the frame.
      const double c0 = std::cos(o0.yaw), s0 = std::sin(o0.yaw);
      const double dx = c0 * (o.x - o0.x) + s0 * (o.y - o0.y), dy = -s0 * (o.x - o0.x) + c0 * (o.y - o0.y);
      const double c = std::cos(start_.yaw), s = std::sin(start_.yaw);
      origin_ = {start_.x + c * dx - s * dy, start_.y + s * dx + c * dy,
                 std::remainder(start_.yaw + o.yaw - o0.yaw, 2 * M_PI)};
    }
    originSet_.store(true, std::memory_order_release);
    if (origins_ != nullptr) origins_->publish(origin_);
    return {0, 0};
  }
  if (odometry_.empty()) return {0, 0};
  const double yaw = odometry_.newest().odometry.yaw;
  if (turning_) {
    const double step = std::abs(std::remainder(yaw - turnFrom_, 2 * M_PI));
    if (step < kLookStep) return {0, kLookSpeed};
    turning_ = false;
    turned_ += step;
    pauseUntil_ = now + rt::fromSeconds(kLookPause);
    if (turned_ > 4 * M_PI) finish(MissionEnd::TrackingLost);  // two turns and still no map
    return {0, 0};
  }
  if (now < pauseUntil_) return {0, 0};
  if (pauseUntil_ == 0) {  // the first look: after a pause at the start
    pauseUntil_ = now + rt::fromSeconds(kLookPause);
    return {0, 0};
  }
  turning_ = true;
  turnFrom_ = yaw;
  return {0, kLookSpeed};
}

const mapping::DepthScan* NavigationTask::obstaclesOf(rt::Nanos stamp) const noexcept {
  for (const DepthObstacles& d : recent_) {
    if (d.stamp == stamp && stamp != 0) return &d.scan;
  }
  return nullptr;
}

mapping::Velocity NavigationTask::recover(rt::Nanos now, const mapping::Scan* scan) noexcept {
  if (odometry_.empty()) return {0, 0};
  const double t = rt::toSeconds(now), yaw = odometry_.newest().odometry.yaw;
  if (now == lostSince_) recovery_.start(t, yaw, out_.w);  // the first run LOST: out_ is the last command
  const mapping::Pose2 keyframe = basePose(pose_.recoveryTwc, CameraMount{}, origin_);
  const mapping::Velocity v =
      recovery_.step(t, yaw, out_.base, pose_.haveRecovery ? &keyframe : nullptr, scan, *follower_);
  if (recovery_.failed()) finish(MissionEnd::TrackingLost);
  return v;
}

void NavigationTask::run(const rt::TaskContext&) noexcept {
  const rt::Nanos now = clock_.now();
  const bool newPose = tracking_.latestPose(pose_);
  havePose_ = havePose_ || newPose;
  if (StampedOdometry o; motor_.odometry(OdometryReader::Navigation, o)) odometry_.push(o);
  if (scans_ != nullptr && scans_->latest(scan_)) haveScan_ = true;
  while (obstacles_ != nullptr && obstacles_->try_pop(recent_[nextRecent_])) {
    nextRecent_ = (nextRecent_ + 1) % recent_.size();
  }
  if (const auto stop = static_cast<MissionEnd>(stopRequest_.load(std::memory_order_relaxed));
      stop != MissionEnd::None) {
    finish(stop);
  }

  const bool ok = havePose_ && pose_.state == static_cast<int>(slam::TrackingState::Ok);
  const bool lost = havePose_ && pose_.state == static_cast<int>(slam::TrackingState::Lost);
  if (lost && lostSince_ < 0) lostSince_ = now;
  if (ok) lostSince_ = -1;
  const auto current = [now](rt::Nanos stamp) {
    return now - stamp <= rt::fromSeconds(kStaleS) && stamp - now <= rt::fromSeconds(kAheadS);
  };
  const bool poseFresh = havePose_ && current(pose_.stamp);
  const bool scanFresh = haveScan_ && current(scan_.stamp);
  const bool fresh = ok && poseFresh && scanFresh;
  const mapping::Scan scan{scan_.angleMin, scan_.angleIncrement, scan_.rangeMin,
                           scan_.rangeMax, scan_.ranges.data(),  scan_.count};

  mapping::Velocity cmd{0, 0};
  bool blind = false;  // following, but the pose or the scan is not fresh: zero now (a safety stop), no ramp
  out_.state = MissionState::Idle;
  if (ended() != MissionEnd::None) {
    out_.state = ended() == MissionEnd::RouteDone ? MissionState::Done
                 : ended() == MissionEnd::Stopped ? MissionState::Stopped
                                                  : MissionState::Fault;
  } else if (follower_ != nullptr && !initialised_) {
    out_.state = MissionState::Exploring;
    cmd = lookAround(now);
  } else if (follower_ != nullptr) {
    out_.state = lostSince_ >= 0 ? MissionState::Recovering : MissionState::Exploring;
    if (ok || lost) out_.base = basePose(pose_.Twc, CameraMount{}, origin_);  // LOST: the dead reckoning
    if ((ok || lost) && newPose) {
      if (const mapping::DepthScan* d = obstaclesOf(pose_.stamp)) follower_->addObstacles(out_.base, d->view());
    }
    if (lostSince_ >= 0) {
      const mapping::Velocity recovery = recover(now, scanFresh ? &scan : nullptr);
      if (poseFresh) cmd = recovery;  // frames still arrive: tracking can see what the recovery shows it
      blind = !poseFresh;
    } else if (fresh) {
      cmd = follower_->update(rt::toSeconds(now), out_.base, &scan);
      if (follower_->state() == mission::RouteFollower::State::Done) finish(MissionEnd::RouteDone);
    } else {
      blind = true;
    }
  }
  motor_.command(can::VelocityCommand{cmd.v, cmd.w, now, blind});
  out_.stamp = now;
  out_.v = cmd.v;
  out_.w = cmd.w;
  if (follower_ != nullptr) {
    mission::Event e;
    while (follower_->nextEvent(e)) {
      if (events_ < kMaxEvents) log_[events_++] = e;
    }
    out_.waypoint = follower_->currentWaypoint();
    waypoint_.store(out_.waypoint, std::memory_order_relaxed);
    out_.waypoints = static_cast<int>(follower_->route().size());
    out_.reached = follower_->counters().reached;
    out_.skipped = follower_->counters().skipped;
  }
  status_.publish(MissionStatus(out_));
}

}  // namespace explorb::app
