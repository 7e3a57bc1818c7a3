#include "firmware_app/topology/Deployment.hpp"

#include <cstdlib>
#include <ctime>
#include <string_view>
#include <type_traits>
#include <utility>

#include "drivers/can/device/DriveSetup.hpp"
#include "drivers/can/transport/SocketCanTransport.hpp"
#include "drivers/can/transport/UdpTransport.hpp"
#include "drivers/formats/RouteFile.hpp"

namespace explorb::app {

Deployment::Deployment(const Options& options) : options_(options) {
  // The table is the single source; the configuration may only turn OS privileges off.
  for (std::size_t w = 0; w < workers_.size(); ++w) {
    workers_[w] = table::kWorkers[w];
    if (!options.realtime.schedFifo) workers_[w].priority = 0;
    if (!options.realtime.cpuAffinity) workers_[w].cpu = -1;
  }
  scheduler_ = std::make_unique<rt::Scheduler>(workers_, table::kTasks);
}

// A stream that stops is noticed at navigation's next run and the zero sent at motor_control's.
static_assert(rt::fromSeconds(NavigationTask::kStaleS) + table::periodOf("navigation") +
                      table::periodOf("motor_control") <=
                  rt::fromSeconds(NavigationTask::kStopWithinS),
              "a stopped sensor stream must stop the robot within SPEC's 200 ms");

std::string Deployment::start() {
  if (!scheduler_->tableErrors().empty()) return "task table: " + scheduler_->tableErrors().front();
  processSteps_ = rt::setupProcess({options_.realtime.lockMemory, std::size_t{options_.realtime.prefaultHeapMiB} << 20,
                                    options_.realtime.cpuLatencyQos});
  static constexpr StartupStep kSteps[] = {
      {"dds", [](Deployment& d) { return d.startDds(); }, {}},                // the participant
      {"can", [](Deployment& d) { return d.startCan(); }, {}},                // the drives
      {"slam", [](Deployment& d) { return d.startSlam(); }, {"dds", "can"}},  // camera readers, wheel odometry
      {"mission", [](Deployment& d) { return d.startMission(); }, {"dds", "can", "slam"}},  // lidar, motor, the pose
      {"telemetry", [](Deployment& d) { return d.startTelemetry(); }, {"dds", "slam", "mission"}},  // what it reports
  };
  static_assert(inOrder(kSteps), "a start-up step comes before a step it uses");
  for (const StartupStep& step : kSteps) {
    const rt::StepResult r = step.run(*this);
    if (!fatal_.empty()) return fatal_;  // a configuration error: nothing is started
    if (!r.step.empty()) processSteps_.push_back(r);
  }
  // Each task of the table and the component that runs it (the table's names are its keys).
  const std::pair<std::string_view, rt::Runnable*> bindings[] = {
      {"motor_control", motor_.get()},
      {"tracking", tracking_.get()},
      {"map_snapshot", snapshotTask_.get()},
      {"camera_input", cameraTask_.get()},
      {"sensor_input", sensorInput_.get()},
      {"navigation", navigation_.get()},
      {"local_mapping", localMapping_.get()},
      {"graph_extraction", graph_.get()},
      {"loop_closing", loopClosing_.get()},
      {"health", health_.get()},
      {"heartbeat", &heartbeat_},
      {"telemetry", telemetry_.get()},
  };
  for (const auto& [name, task] : bindings) {
    if (!scheduler_->bind(name, *task))
      return "the task table lacks the task " + std::string(name) + " the deployment binds";
  }
  scheduler_->setOverrunHook({&Deployment::onOverrun, this});
  if (!scheduler_->enableStallWitness(table::kStallWitness)) return "the stall witness could not be set up";
  std::string err = scheduler_->start();
  startedAt_ = rt::monotonicNow();
  return err;
}

rt::StepResult Deployment::startDds() {
  rt::StepResult r{"DDS participant on domain " + std::to_string(options_.dds.domainId), false, {}};
  auto created = dds::Participant::create({options_.dds.domainId, options_.dds.deploymentXml});
  if (auto* s = std::get_if<dds::Status>(&created)) {
    r.message = "refused: " + s->message() + "; no telemetry";
    return r;
  }
  participant_.emplace(std::move(std::get<dds::Participant>(created)));
  r.ok = true;
  r.message = options_.dds.deploymentXml.empty() ? "embedded localhost-only configuration"
                                                 : "embedded configuration + dds.deployment_xml";
  if (std::getenv("CYCLONEDDS_URI") != nullptr) r.message += " + CYCLONEDDS_URI";
  r.message += "; " + participant_->network().describe();
  if (options_.clock.source == ClockSource::RtClock) {
    auto clock = sensors::ClockInput::create(*participant_, simClock_);
    if (auto* s = std::get_if<dds::Status>(&clock)) {
      r.ok = false;
      r.message += "; rt/clock reader refused: " + s->message();
    } else {
      clockInput_ = std::move(std::get<std::unique_ptr<sensors::ClockInput>>(clock));
      r.message += "; the mission clock follows rt/clock";
    }
  }
  return r;
}

const rt::Clock& Deployment::missionClock() const noexcept {
  if (options_.clock.source == ClockSource::RtClock) return simClock_;
  return rt::MonotonicClock::instance();
}

// The mission: the lidar from DDS and the route follower (mission.mode route), the navigation and
// health tasks. A route that cannot be read stops the start-up (a configuration error).
rt::StepResult Deployment::startMission() {
  const MissionOptions& m = options_.mission;
  rt::StepResult r{"mission (" + std::string(nameOf(m.mode)) + ")", true, {}};
  std::unique_ptr<mission::RouteFollower> follower;
  if (m.mode == MissionMode::Route) {
    auto route = formats::loadRoute(m.route);
    if (auto* e = std::get_if<std::string>(&route)) {
      fatal_ = "mission.route: " + *e;
      return r;
    }
    mission::RouteFollowerOptions o;
    o.tracker.maxLinear = m.maxLinear;
    o.tracker.maxAngular = m.maxAngular;
    std::vector<mapping::Point> points;
    for (const formats::Waypoint& w : std::get<std::vector<formats::Waypoint>>(route)) points.push_back({w.x, w.y});
    follower = std::make_unique<mission::RouteFollower>(points, o);
    r.message = std::to_string(points.size()) + " waypoints from " + m.route;
    if (participant_) {
      auto created = sensors::ScanInput::create(*participant_);
      if (auto* s = std::get_if<dds::Status>(&created)) {
        r.ok = false;
        r.message += "; rt/scan reader refused: " + s->message() + ": the base is held still";
      } else {
        scans_ = std::move(std::get<std::unique_ptr<sensors::ScanInput>>(created));
        r.message += "; lidar rt/scan";
      }
    } else {
      r.ok = false;
      r.message += "; no DDS participant, no lidar: the base is held still";
    }
    if (!camera_) {
      r.ok = false;
      r.message += "; no SLAM camera (slam.enabled): the base is held still";
    }
  } else {
    r.message = "not configured (mission.mode none): the base is held still";
  }
  sensorInput_ = std::make_unique<SensorInputTask>(scans_.get(), clockInput_.get());
  navigation_ = std::make_unique<NavigationTask>(*tracking_, scans_.get(), missionClock(), *motor_, std::move(follower),
                                                 mapping::Pose2{m.startX, m.startY, m.startYaw}, m.lostTimeoutS,
                                                 &origins_, depthObstacles_.get());
  health_ = std::make_unique<HealthTask>(*motor_, *navigation_, clockInput_.get(), scans_.get(), *tracking_,
                                         missionClock(), options_.clock.lostAfterS);
  return r;
}

// Telemetry: state, timing and health over DDS when there is a participant (else the task idles).
rt::StepResult Deployment::startTelemetry() {
  telemetry_ = std::make_unique<TelemetryTask>(participant_ ? &*participant_ : nullptr, *scheduler_, *navigation_,
                                               *health_, *tracking_, camera_.get(), scans_.get());
  return {};  // not a line of the start-up report: its writers are in the DDS step's
}

// The SLAM: the camera from DDS when slam.enabled, and its three tasks (idle without a camera).
rt::StepResult Deployment::startSlam() {
  const SlamOptions& o = options_.slam;
  const CameraOptions& c = options_.camera;
  rt::StepResult r{"SLAM camera", false, {}};
  const sensors::CameraInput::Options cameraOptions{static_cast<std::uint32_t>(c.width),
                                                    static_cast<std::uint32_t>(c.height),
                                                    static_cast<std::uint32_t>(table::kCameraFrames.capacity)};
  if (!o.enabled) {
    r.ok = true;
    r.message = "not configured (slam.enabled false): tracking and local_mapping idle";
  } else if (!participant_) {
    r.message = "no DDS participant: tracking and local_mapping idle";
  } else {
    auto created = sensors::CameraInput::create(*participant_, cameraOptions);
    if (auto* s = std::get_if<dds::Status>(&created)) {
      r.message = "camera readers refused: " + s->message() + "; tracking and local_mapping idle";
    } else {
      camera_ = std::move(std::get<std::unique_ptr<sensors::CameraInput>>(created));
      r.ok = true;
      r.message = "rt/camera/{color,depth}/image_raw, " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                  ", fx " + std::to_string(c.fx);
    }
  }
  slam::RgbdCamera& cam = cam_;
  cam.fx = c.fx;
  cam.fy = c.fy;
  cam.cx = c.cx;
  cam.cy = c.cy;
  cam.bf = c.baseline * c.fx;
  mappingPool_ = std::make_unique<MappingPool>(static_cast<std::uint32_t>(table::kMappingWorkPool.capacity));
  mappingJobs_ = std::make_unique<MappingQueue>(table::kMappingJobs.capacity);
  mappingDone_ = std::make_unique<MappingQueue>(table::kMappingDone.capacity);
  loopPool_ = std::make_unique<LoopPool>(static_cast<std::uint32_t>(table::kLoopWorkPool.capacity));
  loopJobs_ = std::make_unique<LoopQueue>(table::kLoopJobs.capacity);
  loopDone_ = std::make_unique<LoopQueue>(table::kLoopDone.capacity);
  if (camera_ && o.vocabulary != "none") {
    const std::string path = o.vocabulary.empty() ? slam::defaultVocabularyFile() : o.vocabulary;
    auto loaded = slam::Vocabulary::load(path);
    if (auto* v = std::get_if<slam::Vocabulary>(&loaded)) {
      vocabulary_ = std::make_unique<slam::Vocabulary>(std::move(*v));
      r.message += "; vocabulary " + path + " (" + std::to_string(vocabulary_->words()) + " words)";
    } else {
      r.message += "; " + std::get<std::string>(loaded) + ": no relocalisation, no loop closing";
    }
  }
  // slam.orb.*'s one scale pyramid, for every task that weighs observations by their octave.
  const slam::ScalePyramid pyramid = slam::scalePyramid(o.orb);
  localMapping_ =
      std::make_unique<LocalMappingTask>(cam, pyramid, *mappingJobs_, *mappingDone_, scheduler_->notifier("tracking"));
  loopClosing_ = std::make_unique<LoopClosingTask>(
      cam, pyramid.invSigma2, *loopJobs_, *loopDone_, scheduler_->notifier("tracking"),
      scheduler_->notifier("loop_closing"), table::budgetOf("loop_closing"));
  slam::TrackerOptions trackerOptions;
  trackerOptions.odometry.Tbc = cameraInBase(CameraMount{});
  const bool odometry = o.wheelOdometry && motor_->active();
  if (camera_) r.message += odometry ? "; wheel odometry in tracking" : "; no wheel odometry in tracking";
  tracking_ = std::make_unique<TrackingTask>(
      camera_.get(), cam, o.orb, c.width, c.height,
      TrackingLinks{*mappingPool_, *mappingJobs_, *mappingDone_, scheduler_->notifier("local_mapping"),
                    localMapping_->interrupt(), *loopPool_, *loopJobs_, *loopDone_,
                    scheduler_->notifier("loop_closing"), scheduler_->notifier("map_snapshot")},
      vocabulary_.get(), trackerOptions, odometry ? motor_.get() : nullptr);
  depthObstacles_ = std::make_unique<DepthObstacleQueue>(table::kDepthObstacles.capacity);
  cameraTask_ = std::make_unique<CameraInputTask>(camera_.get(), scheduler_->notifier("tracking"),
                                                  depthObstacles_.get(), depthCameraOf(cam, CameraMount{}));
  snapshotTask_ = std::make_unique<MapSnapshotTask>(*tracking_);
  std::string refused;
  telemetry::PoseGraphWriter graphWriter(camera_ && participant_ ? &*participant_ : nullptr, &refused);
  if (!refused.empty()) r.message += "; " + refused;
  const MissionOptions& m = options_.mission;
  graph_ = std::make_unique<GraphTask>(tracking_->snapshots(), cam, pyramid.invSigma2, std::move(graphWriter),
                                       mapping::Pose2{m.startX, m.startY, m.startYaw},
                                       table::budgetOf("graph_extraction"), &origins_);
  return r;
}

// The wheel drives: open the configured bus, configure the drives by SDO and start them (NMT).
// Any failure leaves motor_control idle (the wheels are not driven) and says why.
rt::StepResult Deployment::startCan() {
  const CanOptions& c = options_.can;
  can::BaseControllerOptions o;
  o.leftNode = static_cast<can::canopen::NodeId>(c.leftNode);
  o.rightNode = static_cast<can::canopen::NodeId>(c.rightNode);
  o.geometry.countsPerRev = c.countsPerRev;
  rt::StepResult r{"CAN wheel drives (" + std::string(nameOf(c.transport)) + ")", true, {}};
  std::unique_ptr<can::Transport> bus;
  std::string error;
  if (c.transport == CanTransport::Udp) {
    auto t = can::UdpTransport::open({c.udpLocalHost, static_cast<std::uint16_t>(c.udpLocalPort), c.udpRemoteHost,
                                      static_cast<std::uint16_t>(c.udpRemotePort)});
    if (auto* e = std::get_if<std::string>(&t))
      error = *e;
    else
      bus = std::move(std::get<0>(t));
  } else if (c.transport == CanTransport::SocketCan) {
    auto t = can::SocketCanTransport::open({c.interface, {}, false});
    if (auto* e = std::get_if<std::string>(&t))
      error = *e;
    else
      bus = std::move(std::get<0>(t));
  }
  if (bus) {
    const can::canopen::NodeId nodes[] = {o.leftNode, o.rightNode};
    error = can::configureDrives(*bus, nodes);
    if (error.empty()) canBus_ = std::move(bus);
  }
  if (c.transport == CanTransport::None) {
    r.message = "not configured (can.transport none): motor_control idles";
  } else if (!canBus_) {
    r.ok = false;
    r.message = error + "; motor_control idles, the wheels are not driven";
  } else {
    r.message = "drives " + std::to_string(c.leftNode) + " and " + std::to_string(c.rightNode) +
                " configured (profile velocity, heartbeat 100 ms) and started";
  }
  const rt::TaskSpec* spec = nullptr;
  for (const rt::TaskSpec& t : table::kTasks) {
    if (t.name == "motor_control") spec = &t;
  }
  motor_ = std::make_unique<MotorControlTask>(canBus_.get(), o, spec != nullptr ? spec->budget : rt::kNanosPerMilli,
                                              &missionClock());
  return r;
}

void Deployment::stop() noexcept {
  if (navigation_ && scheduler_->running() && motor_->active()) {
    // Zero velocity through the normal path first, then the workers stop and the drives are disabled.
    navigation_->requestStop(MissionEnd::Stopped);
    timespec settle{0, 200 * 1000 * 1000};  // two motor_control watchdog periods
    nanosleep(&settle, nullptr);
  }
  if (localMapping_) localMapping_->interrupt().store(true);  // a BA in progress ends after its iteration
  if (loopClosing_) loopClosing_->interrupt().store(true);
  if (scheduler_->running()) stoppedAt_ = rt::monotonicNow();
  scheduler_->stop();
  if (motor_ && motor_->active()) {  // zero and shutdown before the bus closes
    motor_->stopDrives();
    drivesStopped_ = true;
  }
}

void Deployment::onOverrun(void* self, const rt::TaskSpec& task, rt::Nanos exec, rt::Nanos cpu) noexcept {
  auto& d = *static_cast<Deployment*>(self);
  if (!d.overruns_.try_push(OverrunEvent{&task, exec, cpu})) d.overrunsLost_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace explorb::app
