#pragma once
// The QoS profiles by name (SPEC section 4, DDS_NOTES "QoS that fit").
//   sensor:  best effort, keep last 1, volatile (camera, depth, lidar, clock: a stale sample is useless)
//   state:   reliable, keep last 10, volatile (state, timing, health, frontiers, commands)
//   latched: reliable, keep last 1, transient local (camera_info, map, pose graph: late joiners get the last)
#include <dds/dds.h>

#include <optional>
#include <string_view>

namespace explorb::dds {

// Enumerators are named for what they are (Reliable is the profile named "state").
enum class QosProfile { Sensor, Reliable, Latched };

[[nodiscard]] std::optional<QosProfile> qosProfileByName(std::string_view name) noexcept;
[[nodiscard]] std::string_view qosProfileName(QosProfile p) noexcept;

// An owned dds_qos_t for the profile.
class Qos {
 public:
  explicit Qos(QosProfile profile);
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  [[nodiscard]] const dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace explorb::dds
