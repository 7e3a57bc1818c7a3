#include "firmware_app/tasks/TrackingTask.hpp"

#include <opencv2/imgproc.hpp>

namespace explorb::app {

TrackingTask::TrackingTask(sensors::CameraInput* in, const slam::RgbdCamera& cam, const slam::OrbOptions& orb,
                           int width, int height, const TrackingLinks& links, const slam::Vocabulary* vocabulary,
                           const slam::TrackerOptions& options, MotorControlTask* odometry)
    : in_(in),
      motor_(odometry),
      orb_(orb, width, height),
      tracker_(cam, orb_.scales(), orb_.invSigma2(), options, vocabulary),
      gray_(height, width, CV_8UC1),
      links_(links) {
  recorded_.reserve(kMaxRecordedFrames);
}

std::vector<std::pair<double, slam::SE3>> TrackingTask::trajectory() const {
  std::vector<std::pair<double, slam::SE3>> out;
  out.reserve(recorded_.size());
  for (const TrackedFrame& f : recorded_) {
    slam::SE3 Tcr = slam::SE3::Identity();
    Tcr.linear() = f.qcr.cast<double>().toRotationMatrix();
    Tcr.translation() = f.tcr.cast<double>();
    out.emplace_back(f.stamp, (Tcr * tracker_.map().keyframe(f.keyframe).Tcw).inverse());
  }
  return out;
}

bool TrackingTask::odometryAt(rt::Nanos stamp, slam::SE3& Twb) noexcept {
  if (motor_ == nullptr) return false;
  for (StampedOdometry o; motor_->odometry(OdometryReader::Tracking, o);) odometry_.push(o);
  can::Odometry at;
  // A frame further than 0.1 s from the odometry (the drives silent, a stale frame) goes without.
  if (!odometry_.at(stamp, at, rt::fromSeconds(0.1))) return false;
  Twb = slam::planarPose(at.x, at.y, at.yaw);
  return true;
}

// A loop's work back: verified, it goes out again with the correction's copy; closed, it is merged
// and its global BA goes out in the same message, with map_snapshot's copy of the map.
void TrackingTask::mergeLoopWork() {
  rt::PoolPtr<LoopJob> job;
  while (links_.fromLoop.try_pop(job)) {
    if (job->globalBa) {
      tracker_.applyGlobalBa(job->ba);
    } else if (job->loop.verified && !job->loop.report.closed) {
      // Verified: the correction's copy (O(map), once per verified loop), and out again.
      if (tracker_.prepareLoopCorrection(job->loop) && links_.toLoop.try_push(std::move(job))) links_.loop.notify();
      job.reset();
      continue;
    } else {
      tracker_.applyLoop(job->loop);
      const slam::LoopReport& r = job->loop.report;
      if (r.closed && loopCount_ < kMaxLoops) {
        loops_[loopCount_++] = {frame_.stamp, r.keyframe, r.loopKeyframe, r.correctionMetres, r.correctionRadians};
      }
    }
    if (tracker_.globalBaDue()) {  // the map's copy is map_snapshot's (after this frame), not this frame's
      job->globalBa = true;
      tracker_.globalBaTaken();
      globalBa_ = std::move(job);
    }
    job.reset();
  }
  if (tracker_.loopDue()) {
    job = links_.loopPool.acquire();
    if (job) {
      job->globalBa = false;
      tracker_.prepareLoop(job->loop);
      if (links_.toLoop.try_push(std::move(job))) links_.loop.notify();
    }
  }
  const slam::PlaceCounters& pc = tracker_.placeCounters();
  counters_.relocalisations.store(static_cast<std::uint64_t>(pc.relocalisations), std::memory_order_relaxed);
  counters_.loopsClosed.store(static_cast<std::uint64_t>(pc.loopsClosed), std::memory_order_relaxed);
  counters_.loopsRejected.store(static_cast<std::uint64_t>(pc.loopsRejected), std::memory_order_relaxed);
  counters_.globalBas.store(static_cast<std::uint64_t>(pc.globalBas), std::memory_order_relaxed);
  counters_.refusedByOdometry.store(static_cast<std::uint64_t>(pc.refusedByOdometry), std::memory_order_relaxed);
  counters_.loopWorkOut.store(tracker_.loopOut(), std::memory_order_relaxed);
}

void TrackingTask::run(const rt::TaskContext&) noexcept {
  rt::PoolPtr<slam::MappingWork> done;
  while (links_.fromMapping.try_pop(done)) {
    tracker_.applyMapping(*done);
    done.reset();
    counters_.mapped.fetch_add(1, std::memory_order_relaxed);
  }
  mergeLoopWork();
  sensors::CameraInput::FramePtr f;
  if (in_ == nullptr || !in_->latest(f)) return;
  const int w = static_cast<int>(f->width), h = static_cast<int>(f->height);
  const cv::Mat rgb(h, w, CV_8UC3, f->color.data());
  const cv::Mat depth(h, w, CV_16UC1, f->depth.data());
  cv::cvtColor(rgb, gray_, cv::COLOR_RGB2GRAY);
  slam::buildFrame(orb_, gray_, depth, 1000.0, rt::toSeconds(f->stamp), frame_);  // depth in mm
  const rt::Nanos stamp = f->stamp;
  f.reset();  // the camera's frame back to its pool before the tracking proper
  slam::SE3 Twb;
  const bool haveOdometry = odometryAt(stamp, Twb);
  const slam::TrackingResult r = tracker_.track(frame_, haveOdometry ? &Twb : nullptr);
  counters_.frames.fetch_add(1, std::memory_order_relaxed);
  if (r.coasting) counters_.coasted.fetch_add(1, std::memory_order_relaxed);
  if (r.rejected) counters_.rejected.fetch_add(1, std::memory_order_relaxed);
  if (r.bridged) counters_.bridged.fetch_add(1, std::memory_order_relaxed);
  (r.state == slam::TrackingState::Ok     ? counters_.tracked
   : r.state == slam::TrackingState::Lost ? counters_.lost
                                          : counters_.waiting)
      .fetch_add(1, std::memory_order_relaxed);
  counters_.state.store(static_cast<int>(r.state), std::memory_order_relaxed);
  PoseEstimate pose;
  pose.stamp = stamp;
  pose.Twc = frame_.Tcw.inverse();
  pose.state = static_cast<int>(r.state);
  if (const int k = tracker_.recoveryKeyframe(); k >= 0) {
    pose.haveRecovery = true;
    pose.recoveryTwc = tracker_.map().keyframe(k).Tcw.inverse();
  }
  pose_.publish(pose);
  if (r.state == slam::TrackingState::Ok) {
    const int ref = tracker_.referenceKeyframe();
    const slam::SE3 Tcr = frame_.Tcw * tracker_.map().keyframe(ref).Tcw.inverse();
    if (recorded_.size() < recorded_.capacity()) {
      recorded_.push_back(
          {frame_.stamp, ref, Eigen::Quaternionf(Tcr.rotation().cast<float>()), Tcr.translation().cast<float>()});
    } else {
      ++notRecorded_;
    }
    if (!live_.try_push({frame_.stamp, pose.Twc})) liveDropped_.fetch_add(1, std::memory_order_relaxed);
  }
  if (r.keyframeWaiting) links_.interruptMapping.store(true, std::memory_order_relaxed);
  if (r.keyframe) {
    counters_.keyframes.fetch_add(1, std::memory_order_relaxed);
    // One work is out at most (the tracker waits for it), and the pool holds two.
    rt::PoolPtr<slam::MappingWork> work = links_.mappingPool.acquire();
    if (work) {
      tracker_.prepareMapping(*work);
      if (links_.toMapping.try_push(std::move(work))) links_.mapping.notify();
    }
  }
  counters_.mapPoints.store(static_cast<std::uint64_t>(tracker_.map().livePoints()), std::memory_order_relaxed);
  if (snapshots_.wanted() || globalBa_) links_.snapshot.notify();  // map_snapshot runs next on this worker
}

// O(map), on request only; the reader and a global BA asking at once share one snapshot.
void TrackingTask::publishSnapshot() {
  const bool forReader = snapshots_.wanted();
  if (!forReader && !globalBa_) return;
  slam::SnapshotPool::Ptr s = snapshotPool_.take(tracker_.map());
  if (globalBa_) {
    globalBa_->map = s;
    if (links_.toLoop.try_push(std::move(globalBa_))) links_.loop.notify();
    globalBa_.reset();
  }
  if (forReader) snapshots_.publish(std::move(s));
}

}  // namespace explorb::app
