#pragma once
// The robot's state to the ground (SPEC section 4): rt/explorb/state, rt/explorb/timing and
// rt/explorb/health, each built from a plain sample the telemetry task fills (tasks/TelemetryTask),
// so that nothing here knows the tasks, the drives or the SLAM.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "firmware_app/telemetry/Publisher.hpp"
#include "realtime/sched/Scheduler.hpp"

namespace explorb::telemetry {

// rt/explorb/state: the mission and the SLAM at one instant (map frame).
struct StateSample {
  rt::Nanos stamp{0};  // the mission clock
  std::uint8_t missionState{0}, trackingState{0};
  double x{0}, y{0}, yaw{0};  // base_link in map (m, rad)
  double v{0}, w{0};          // the commanded velocity (m/s, rad/s)
  double distance{0};         // travelled, from the wheel odometry (m)
  std::uint32_t keyframes{0}, mapPoints{0}, loopClosures{0}, frontiers{0};
  std::uint64_t framesDropped{0};
};

// rt/explorb/health: the drives, the sensor streams and the faults.
struct DriveSample {
  std::uint8_t node{0};
  std::uint8_t state{0};  // explorb_msgs/DriveHealth: DRIVE_UNKNOWN 0, DISABLED 1, ENABLED 2, FAULT 3, LOST 4
  bool alive{false};
  std::uint32_t emergencies{0};
  std::uint16_t lastErrorCode{0};
};
struct SensorSample {
  const char* topic{""};  // a string literal
  double age{0};          // s since the last sample (0: not watched)
  std::uint64_t received{0}, rejected{0}, dropped{0};
};
struct HealthSample {
  rt::Nanos stamp{0};
  std::array<DriveSample, 2> drives{};
  std::array<SensorSample, 2> sensors{};
  std::uint32_t faults{0};
  std::uint64_t canErrorFrames{0};
};

class RobotTelemetry {
 public:
  // Writers for the topics DDS accepts; without a participant, none (every write is then a no-op).
  RobotTelemetry(const dds::Participant* participant, std::size_t tasks);

  void writeState(const StateSample& s) noexcept;
  // Every task of `scheduler`'s table against its budget.
  void writeTiming(rt::Nanos stamp, const rt::Scheduler& scheduler) noexcept;
  void writeHealth(const HealthSample& s) noexcept;

  [[nodiscard]] const PublisherCounters& counters() const noexcept { return counters_; }

 private:
  void count(const dds::Status& s) noexcept;

  std::optional<dds::Writer<dds::State>> state_;
  std::optional<dds::Writer<dds::Timing>> timing_;
  std::optional<dds::Writer<dds::Health>> health_;
  std::vector<explorb_msgs_msg_dds__TaskTiming_> tasks_;
  std::vector<explorb_msgs_msg_dds__DriveHealth_> drives_;
  std::vector<explorb_msgs_msg_dds__SensorHealth_> sensors_;
  PublisherCounters counters_;
};

}  // namespace explorb::telemetry
