// tracking: each run takes the newest camera frame (camera_input over loopback DDS, domain 214),
// tracks it and publishes the pose (camera_input made the frame's depth obstacles); keyframes go to local mapping
// (the real LocalMappingTask, run by the test) and come back merged; map_snapshot is woken when a
// reader asked. The frames are rendered by hand: a textured wall 2 m ahead, the camera sliding
// along it 1 cm a frame, so the true pose of every frame is known. A blank view is LOST.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware_app/slam/frame/Frame.hpp"
#include "firmware_app/tasks/CameraInputTask.hpp"
#include "firmware_app/tasks/LocalMappingTask.hpp"
#include "firmware_app/tasks/MapSnapshotTask.hpp"
#include "firmware_app/tasks/MapFrame.hpp"
#include "firmware_app/tasks/TrackingTask.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/unit/tasks/CameraFeed.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"
#include "tests/unit/tasks/WallScene.hpp"

namespace explorb::app {
namespace {

constexpr std::uint32_t kDomain = 214;
using tasktest::kH;
using tasktest::kW;
using tasktest::kWallZ;
using tasktest::render;
using tasktest::View;
using tasktest::wallTexture;
constexpr double kStep = 0.01;  // m the camera moves along +x each frame

struct Rig {
  slam::RgbdCamera cam;
  slam::ScalePyramid pyramid = slam::scalePyramid(slam::OrbOptions{});
  MappingPool mappingPool{2};
  MappingQueue toMapping{2}, fromMapping{2};
  LoopPool loopPool{2};
  LoopQueue toLoop{2}, fromLoop{2};
  tasktest::NotifyProbe wakeTracking, wakeMapping, wakeLoop, wakeSnapshot;
  LocalMappingTask mapping{cam, pyramid, toMapping, fromMapping, wakeTracking.notifier()};
  std::unique_ptr<sensors::CameraInput> camera;
  DepthObstacleQueue obstacles{64};
  std::unique_ptr<CameraInputTask> cameraTask;
  std::unique_ptr<TrackingTask> tracking;

  explicit Rig(const dds::Participant& p) {
    auto created = sensors::CameraInput::create(p, {kW, kH, 5});
    if (auto* c = std::get_if<std::unique_ptr<sensors::CameraInput>>(&created)) camera = std::move(*c);
    cameraTask = std::make_unique<CameraInputTask>(camera.get(), wakeTracking.notifier(), &obstacles,
                                                   depthCameraOf(cam, CameraMount{}));
    tracking = std::make_unique<TrackingTask>(
        camera.get(), cam, slam::OrbOptions{}, kW, kH,
        TrackingLinks{mappingPool, toMapping, fromMapping, wakeMapping.notifier(), mapping.interrupt(), loopPool,
                      toLoop, fromLoop, wakeLoop.notifier(), wakeSnapshot.notifier()},
        nullptr);
  }
  // camera_input until the frame is there, then one tracking run; local mapping when woken.
  void frame(tasktest::CameraFeed& feed, const View& view, rt::Nanos stamp) {
    const std::uint64_t published = camera->counters().published;
    ASSERT_TRUE(feed.writeColor(view.rgb.data, kW, kH, stamp));
    ASSERT_TRUE(feed.writeDepth(view.depth.data(), kW, kH, stamp));
    ASSERT_TRUE(tasktest::pollUntil([&] {
      cameraTask->run(rt::TaskContext{stamp, stamp});
      return camera->counters().published > published;
    }));
    {
      const test::AllocationScope scope;
      tracking->run(rt::TaskContext{stamp, stamp});
      trackingAllocations += scope.count();
    }
    if (wakeMapping.count() > mappingRuns) {
      mapping.run(rt::TaskContext{stamp, stamp});
      ++mappingRuns;
    }
  }
  std::uint64_t mappingRuns{0};
  std::uint64_t trackingAllocations{0};  // in tracking's runs only
};

TEST(TrackingTask, TracksASlidingViewOfAWallAndMapsItsKeyframes) {
  auto participant = tasktest::loopback(kDomain);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  tasktest::CameraFeed feed(std::get<dds::Participant>(participant));
  ASSERT_TRUE(feed.ok());
  Rig rig(std::get<dds::Participant>(participant));
  ASSERT_TRUE(rig.camera);
  const SlamCounters& c = rig.tracking->counters();
  const cv::Mat texture = wallTexture();

  // No frame yet: a run does nothing, and allocates nothing.
  {
    const test::AllocationScope scope;
    rig.tracking->run(rt::TaskContext{0, 0});
    EXPECT_EQ(scope.count(), 0u) << "a run without a frame allocated";
  }
  EXPECT_EQ(c.frames.load(), 0u);
  PoseEstimate pose;
  EXPECT_FALSE(rig.tracking->latestPose(pose));

  constexpr int kFrames = 40;
  View view;
  int ok = 0;
  for (int k = 0; k < kFrames; ++k) {
    const rt::Nanos stamp = rt::fromSeconds(10) + k * 33 * rt::kNanosPerMilli;
    render(texture, rig.cam, kStep * k, view);
    rig.frame(feed, view, stamp);
    ASSERT_TRUE(rig.tracking->latestPose(pose)) << "frame " << k;
    EXPECT_EQ(pose.stamp, stamp);
    if (pose.state != static_cast<int>(slam::TrackingState::Ok)) continue;
    ++ok;
    // The SLAM's world is the first camera's frame: the camera is at (k * step, 0, 0), not turned.
    const slam::Vec3 t = pose.Twc.translation();
    EXPECT_NEAR(t.x(), kStep * k, 0.02) << "frame " << k;
    EXPECT_NEAR(t.y(), 0, 0.02) << "frame " << k;
    EXPECT_NEAR(t.z(), 0, 0.02) << "frame " << k;
    EXPECT_LT(Eigen::AngleAxisd(pose.Twc.rotation()).angle(), 0.02) << "frame " << k;
  }
  EXPECT_GE(ok, kFrames - 1) << "every frame tracked (the first may only initialise)";
  EXPECT_EQ(c.frames.load(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(c.tracked.load() + c.lost.load() + c.waiting.load(), c.frames.load());
  EXPECT_EQ(c.lost.load(), 0u);
  EXPECT_EQ(c.state.load(), static_cast<int>(slam::TrackingState::Ok));
  EXPECT_GT(c.mapPoints.load(), 100u);
  // The wall as the obstacles of the frame's depth (camera_input's, one per frame, stamped as the
  // frame's pose): 2 m ahead of the camera, 2.2 m from the base centre.
  DepthObstacles d, last;
  std::size_t made = 0;
  while (rig.obstacles.try_pop(d)) {
    last = d;
    ++made;
  }
  EXPECT_EQ(made, static_cast<std::size_t>(kFrames));
  EXPECT_EQ(last.stamp, pose.stamp);
  EXPECT_NEAR(last.scan.ranges[mapping::DepthScan::kBeams / 2], kWallZ + 0.2, 0.05);
  // 40 cm along the wall: keyframes were made, each went to local mapping and came back merged.
  EXPECT_GE(c.keyframes.load(), 2u);
  EXPECT_EQ(rig.wakeMapping.count(), rig.mappingRuns);
  EXPECT_GE(rig.mappingRuns, 1u);
  EXPECT_GE(c.mapped.load() + 1, rig.mappingRuns) << "merged at the next frame (the last one may still be out)";
  EXPECT_EQ(rig.wakeLoop.count(), 0u) << "no vocabulary: no loops";

  // A reader asks for the map: the next frame wakes map_snapshot, which copies it.
  rig.tracking->snapshots().request();
  EXPECT_EQ(rig.wakeSnapshot.count(), 0u);
  render(texture, rig.cam, kStep * kFrames, view);
  rig.frame(feed, view, rt::fromSeconds(10) + kFrames * 33 * rt::kNanosPerMilli);
  EXPECT_EQ(rig.wakeSnapshot.count(), 1u);
  MapSnapshotTask snapshot(*rig.tracking);
  snapshot.run(rt::TaskContext{0, 0});
  slam::SnapshotChannel::Ptr s;
  ASSERT_TRUE(rig.tracking->snapshots().take(s));
  EXPECT_EQ(static_cast<int>(s->keyframes.size()), rig.tracking->tracker().map().keyframes());
  EXPECT_GE(s->keyframes.size(), 2u);

  // Allocations once running. The ORB extractor's are OpenCV's (cv::resize, cv::GaussianBlur,
  // cv::FAST; see OrbExtractor.hpp), so a frame is measured against the same frame built by an
  // extractor of the test's own: on a frame that makes no keyframe and merges nothing, tracking's
  // run allocates nothing beyond them (the Tracker, the pose mailbox: none).
  // Keyframe frames grow the map (reported, not bounded).
  // OpenCV on the calling thread only for this part: with its worker threads, how many of its
  // allocations land on this thread varies from frame to frame (by a few, either way).
  const int cvThreads = cv::getNumThreads();
  cv::setNumThreads(0);
  slam::OrbExtractor orb(slam::OrbOptions{}, kW, kH);
  slam::Frame reference;
  cv::Mat gray(kH, kW, CV_8UC1);
  int ordinary = 0;
  std::uint64_t keyframeAllocations = 0, keyframeFrames = 0, lastOpencv = 0;
  for (int k = kFrames + 1; k < kFrames + 16; ++k) {
    render(texture, rig.cam, kStep * k, view);
    const rt::Nanos stamp = rt::fromSeconds(10) + k * 33 * rt::kNanosPerMilli;
    const cv::Mat depth(kH, kW, CV_16UC1, view.depth.data());
    const std::uint64_t before = test::allocationsOfThisThread();
    cv::cvtColor(view.rgb, gray, cv::COLOR_RGB2GRAY);
    slam::buildFrame(orb, gray, depth, 1000.0, rt::toSeconds(stamp), reference);
    const std::uint64_t opencv = test::allocationsOfThisThread() - before;
    lastOpencv = opencv;
    const std::uint64_t keyframes = c.keyframes.load(), mapped = c.mapped.load(), runs = rig.trackingAllocations;
    rig.frame(feed, view, stamp);
    const std::uint64_t run = rig.trackingAllocations - runs;
    if (k <= kFrames + 2) continue;  // the extractor of the test's own warms up
    if (c.keyframes.load() != keyframes || c.mapped.load() != mapped) {
      keyframeAllocations += run;
      ++keyframeFrames;
      continue;
    }
    ++ordinary;
    EXPECT_EQ(run, opencv) << "frame " << k << ": tracking allocated beyond the extractor's OpenCV calls";
  }
  cv::setNumThreads(cvThreads);
  EXPECT_GE(ordinary, 5);
  std::printf(
      "tracking: %llu allocations per ordinary frame (OpenCV's, in the extractor); %.0f per frame that "
      "made or merged a keyframe (%llu such)\n",
      static_cast<unsigned long long>(lastOpencv),
      keyframeFrames > 0 ? static_cast<double>(keyframeAllocations) / static_cast<double>(keyframeFrames) : 0.0,
      static_cast<unsigned long long>(keyframeFrames));
  // A blank view (a wall without texture): nothing to track, LOST.
  view.rgb.setTo(cv::Scalar(128, 128, 128));
  for (int k = kFrames + 16; k < kFrames + 26 && c.lost.load() == 0; ++k) {
    rig.frame(feed, view, rt::fromSeconds(10) + k * 33 * rt::kNanosPerMilli);
  }
  EXPECT_GT(c.lost.load(), 0u);
  ASSERT_TRUE(rig.tracking->latestPose(pose));
  EXPECT_EQ(pose.state, static_cast<int>(slam::TrackingState::Lost));
  EXPECT_EQ(c.state.load(), static_cast<int>(slam::TrackingState::Lost));
}

}  // namespace
}  // namespace explorb::app
