// camera_input: each run pairs what DDS has of colour and depth into a pooled frame (latest wins)
// and wakes tracking only when a new frame is there; without a camera it idles. Each frame's depth
// becomes navigation's obstacles, queued with its stamp.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "firmware_app/tasks/CameraInputTask.hpp"
#include "tests/unit/tasks/CameraFeed.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"

namespace explorb::app {
namespace {

constexpr std::uint32_t kDomain = 212;
constexpr std::uint32_t kW = 64, kH = 48;

// A camera (kW x kH) and a feed writing to it, over loopback DDS on a domain of the test's own.
struct LoopbackCamera {
  std::variant<dds::Participant, dds::Status> participant;
  std::unique_ptr<sensors::CameraInput> camera;
  std::optional<tasktest::CameraFeed> feed;
  explicit LoopbackCamera(std::uint32_t domain) : participant(tasktest::loopback(domain)) {
    const auto* p = std::get_if<dds::Participant>(&participant);
    if (p == nullptr) return;
    auto created = sensors::CameraInput::create(*p, {kW, kH, 5});
    if (auto* c = std::get_if<std::unique_ptr<sensors::CameraInput>>(&created)) camera = std::move(*c);
    feed.emplace(*p);
  }
  [[nodiscard]] bool ok() const { return camera != nullptr && feed && feed->ok(); }
  // Writes one colour + depth pair stamped `stamp` and runs `task` until `published` frames are out.
  [[nodiscard]] bool send(CameraInputTask& task, const std::vector<std::uint8_t>& rgb,
                          const std::vector<std::uint16_t>& depth, rt::Nanos stamp, std::uint64_t published) {
    return feed->writeColor(rgb.data(), kW, kH, stamp) && feed->writeDepth(depth.data(), kW, kH, stamp) &&
           tasktest::pollUntil([&] {
             task.run(rt::TaskContext{stamp, stamp});
             return camera->counters().published >= published;
           });
  }
};

TEST(CameraInputTask, WithoutACameraItNeverWakesTracking) {
  tasktest::NotifyProbe tracking;
  ASSERT_TRUE(tracking.notifier().valid());
  CameraInputTask task(nullptr, tracking.notifier());
  for (int i = 0; i < 5; ++i) task.run(rt::TaskContext{i, i});
  EXPECT_EQ(tracking.count(), 0u);
}

TEST(CameraInputTask, PairsColourAndDepthAndWakesTrackingOncePerFrame) {
  LoopbackCamera rig(kDomain);
  ASSERT_TRUE(rig.ok());
  sensors::CameraInput& camera = *rig.camera;
  tasktest::CameraFeed& feed = *rig.feed;
  tasktest::NotifyProbe tracking;
  CameraInputTask task(&camera, tracking.notifier());
  rt::Nanos t = 0;
  auto run = [&] { task.run(rt::TaskContext{t, t}); };

  run();
  EXPECT_EQ(tracking.count(), 0u) << "no frame, no wake-up";

  std::vector<std::uint8_t> rgb(kW * kH * 3);
  std::vector<std::uint16_t> depth(kW * kH);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i % 251);
  for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = static_cast<std::uint16_t>(1000 + i);
  const rt::Nanos stamp = rt::fromSeconds(3.25);
  // Colour alone is not a frame: runs for about 20 ms, time for it to arrive (arrived or not,
  // nothing may be published).
  ASSERT_TRUE(feed.writeColor(rgb.data(), kW, kH, stamp));
  for (int i = 0; i < 20; ++i) {
    run();
    (void)tasktest::pollUntil([] { return false; }, 0.001);  // 1 ms
  }
  EXPECT_EQ(camera.counters().published, 0u);
  EXPECT_EQ(tracking.count(), 0u);
  // Then its depth: the pair is published and tracking woken, once.
  ASSERT_TRUE(feed.writeDepth(depth.data(), kW, kH, stamp));
  ASSERT_TRUE(tasktest::pollUntil([&] {
    run();
    return camera.counters().published >= 1;
  }));
  EXPECT_EQ(tracking.count(), 1u);
  for (int i = 0; i < 3; ++i) run();
  EXPECT_EQ(tracking.count(), 1u) << "no new frame, no new wake-up";
  sensors::CameraInput::FramePtr f;
  ASSERT_TRUE(camera.latest(f));
  EXPECT_EQ(f->stamp, stamp);
  EXPECT_EQ(f->width, kW);
  EXPECT_EQ(f->height, kH);
  EXPECT_EQ(f->color[0], rgb[0]);
  EXPECT_EQ(f->color[rgb.size() - 1], rgb.back());
  EXPECT_EQ(f->depth[depth.size() - 1], depth.back());
  f.reset();

  // Two frames before tracking takes one: both woke it, the newest wins, the other is counted.
  for (int k = 1; k <= 2; ++k) {
    const rt::Nanos s = stamp + k * 33 * rt::kNanosPerMilli;
    depth[0] = static_cast<std::uint16_t>(k);
    ASSERT_TRUE(feed.writeColor(rgb.data(), kW, kH, s));
    ASSERT_TRUE(feed.writeDepth(depth.data(), kW, kH, s));
    ASSERT_TRUE(tasktest::pollUntil([&] {
      run();
      return camera.counters().published >= static_cast<std::uint64_t>(1 + k);
    }));
  }
  EXPECT_EQ(tracking.count(), 3u);
  ASSERT_TRUE(camera.latest(f));
  EXPECT_EQ(f->stamp, stamp + 66 * rt::kNanosPerMilli);
  EXPECT_EQ(f->depth[0], 2);
  const sensors::CameraInputCounters c = camera.counters();
  EXPECT_EQ(c.overwritten, 1u);
  EXPECT_EQ(c.unpaired + c.poolEmpty + c.wrongFormat + c.rejected, 0u);
}

// Any participant on the domain may send well-formed images of another size: they are not this
// camera's (tracking's extractor is sized for the configured one), so they are counted, not handed on.
TEST(CameraInputTask, ImagesOfAnotherSizeThanTheConfiguredCameraAreCountedAndDropped) {
  LoopbackCamera rig(220);
  ASSERT_TRUE(rig.ok());
  sensors::CameraInput& camera = *rig.camera;
  tasktest::CameraFeed& feed = *rig.feed;
  tasktest::NotifyProbe tracking;
  CameraInputTask task(&camera, tracking.notifier());
  for (const auto& [w, h] : {std::pair<std::uint32_t, std::uint32_t>{kW / 2, kH / 2}, {kW, kH + 2}, {kW + 2, kH}}) {
    const std::vector<std::uint8_t> rgb(std::size_t{w} * h * 3, 7);
    const std::vector<std::uint16_t> depth(std::size_t{w} * h, 1000);
    const std::uint64_t before = camera.counters().wrongFormat;
    ASSERT_TRUE(feed.writeColor(rgb.data(), w, h, rt::fromSeconds(1)));
    ASSERT_TRUE(feed.writeDepth(depth.data(), w, h, rt::fromSeconds(1)));
    EXPECT_TRUE(tasktest::pollUntil([&] {
      task.run(rt::TaskContext{0, 0});
      return camera.counters().wrongFormat >= before + 2;
    })) << w
        << "x" << h;
  }
  EXPECT_EQ(camera.counters().published, 0u);
  EXPECT_EQ(tracking.count(), 0u);
  sensors::CameraInput::FramePtr f;
  EXPECT_FALSE(camera.latest(f));
}

TEST(CameraInputTask, EachFramesDepthBecomesObstaclesWithItsStampAndAFullQueueIsCounted) {
  LoopbackCamera rig(219);
  ASSERT_TRUE(rig.ok());
  sensors::CameraInput& camera = *rig.camera;
  tasktest::NotifyProbe tracking;
  DepthObstacleQueue obstacles(2);
  // A 64 x 48 camera with a 60 degree view, 0.2 m ahead of the base centre: a wall 1.5 m ahead.
  const mapping::DepthCamera cam{55.4, 55.4, 31.5, 23.5, 0.2, 0.21};
  CameraInputTask task(&camera, tracking.notifier(), &obstacles, cam);
  std::vector<std::uint8_t> rgb(kW * kH * 3, 100);
  const std::vector<std::uint16_t> depth(kW * kH, 1500);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(rig.send(task, rgb, depth, rt::fromSeconds(1.0) + k * 33 * rt::kNanosPerMilli,
                         static_cast<std::uint64_t>(k + 1)));
  }
  EXPECT_EQ(task.obstaclesDropped(), 1u) << "the third frame found the queue of two full";
  DepthObstacles d;
  ASSERT_TRUE(obstacles.try_pop(d));
  EXPECT_EQ(d.stamp, rt::fromSeconds(1.0));
  float nearest = 1e9F;  // the beam through the image's centre column (the others are farther)
  for (const float r : d.scan.ranges) {
    if (r > 0) nearest = std::min(nearest, r);
  }
  EXPECT_NEAR(nearest, 1.7, 0.03) << "1.5 m ahead of the camera";
  ASSERT_TRUE(obstacles.try_pop(d));
  EXPECT_EQ(d.stamp, rt::fromSeconds(1.0) + 33 * rt::kNanosPerMilli);
  EXPECT_FALSE(obstacles.try_pop(d));
}

}  // namespace
}  // namespace explorb::app
