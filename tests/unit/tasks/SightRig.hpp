#pragma once
// navigation (and health beside it) with everything they read live, each task run by the test one
// 50 ms period at a time: tracking on camera_input (a still view of the rendered wall 2 m ahead,
// or a blank one) over loopback DDS, sensor_input's scans (open space, 5 m every way), the drives
// (DriveRig). The route is the test's; the start pose (1, 2, 0).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <variant>
#include <vector>

#include "firmware_app/tasks/CameraInputTask.hpp"
#include "firmware_app/tasks/NavigationTask.hpp"
#include "firmware_app/tasks/SensorInputTask.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/unit/tasks/CameraFeed.hpp"
#include "tests/unit/tasks/TaskRigs.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"
#include "tests/unit/tasks/WallScene.hpp"

namespace explorb::app::tasktest {

struct SightRig {
  DriveRig drives;
  dds::Participant participant;
  CameraFeed feed{participant};
  std::unique_ptr<sensors::CameraInput> camera = take(sensors::CameraInput::create(participant, {kW, kH, 5}));
  std::unique_ptr<sensors::ScanInput> scans = take(sensors::ScanInput::create(participant));
  std::variant<dds::Writer<dds::LaserScan>, dds::Status> scanWriter =
      dds::Writer<dds::LaserScan>::create(participant, "rt/scan", dds::qosOf("rt/scan"));
  IdleSlam links;  // the pools and queues (nothing consumes them: no keyframe is due on a still view)
  TrackingTask tracking{camera.get(),
                        links.cam,
                        slam::OrbOptions{},
                        kW,
                        kH,
                        TrackingLinks{links.mappingPool,
                                      links.toMapping,
                                      links.fromMapping,
                                      {},
                                      links.interruptMapping,
                                      links.loopPool,
                                      links.toLoop,
                                      links.fromLoop,
                                      {},
                                      {}},
                        nullptr};
  DepthObstacleQueue obstacles{8};
  CameraInputTask cameraTask{camera.get(), {}, &obstacles, depthCameraOf(links.cam, CameraMount{})};
  SensorInputTask sensorTask{scans.get(), nullptr};
  NavigationTask nav;
  View wall, blank;
  std::vector<float> ranges = std::vector<float>(360, 5.0F);
  std::uint64_t navAllocations{0};
  bool framing{true}, scanning{true};  // step() sends a camera frame, a scan
  rt::Nanos scanAhead{0};              // the scans' stamps ahead of the clock (a wrong clock)

  SightRig(dds::Participant p, std::vector<mapping::Point> route)
      : participant(std::move(p)),
        nav(tracking, scans.get(), drives.clock, drives.motor, std::make_unique<mission::RouteFollower>(route),
            {1.0, 2.0, 0.0}, 5.0, nullptr, &obstacles) {
    render(wallTexture(), links.cam, 0, wall);
    blank.rgb.setTo(cv::Scalar(128, 128, 128));
  }
  template <typename T>
  static std::unique_ptr<T> take(std::variant<std::unique_ptr<T>, dds::Status> v) {
    if (auto* s = std::get_if<dds::Status>(&v)) ADD_FAILURE() << s->message();
    return std::get_if<std::unique_ptr<T>>(&v) != nullptr ? std::move(std::get<std::unique_ptr<T>>(v)) : nullptr;
  }
  // One navigation period (50 ms): a frame through camera_input and tracking, a scan through
  // sensor_input (each unless turned off: framing, scanning), all stamped now; navigation's run; five motor_control
  // cycles. Its status, unless `takeStatus` is false: then it is left for navigation's one reader (telemetry) and {}
  // returned.
  MissionStatus step(bool seeing, bool takeStatus = true) {
    const rt::Nanos t = drives.now();
    const View& v = seeing ? wall : blank;
    const std::uint64_t frames = camera->counters().published, scansIn = scans->received() + scans->outOfOrder();
    if (framing) {
      EXPECT_TRUE(feed.writeColor(v.rgb.data, kW, kH, t) && feed.writeDepth(v.depth.data(), kW, kH, t));
    }
    if (scanning) {
      EXPECT_TRUE(std::get<0>(scanWriter).write(scanMessage(ranges, t + scanAhead)).ok());
    }
    EXPECT_TRUE(pollUntil([&] {
      cameraTask.run(rt::TaskContext{t, t});
      sensorTask.run(rt::TaskContext{t, t});
      return (!framing || camera->counters().published > frames) &&
             (!scanning || scans->received() + scans->outOfOrder() > scansIn);
    }));
    tracking.run(rt::TaskContext{t, t});
    MissionStatus s{};
    {
      const test::AllocationScope scope;
      nav.run(rt::TaskContext{t, t});
      navAllocations += scope.count();
    }
    if (takeStatus) {
      EXPECT_TRUE(nav.status(s));
    }
    for (int i = 0; i < 5; ++i) drives.cycle();
    return s;
  }
};

}  // namespace explorb::app::tasktest
