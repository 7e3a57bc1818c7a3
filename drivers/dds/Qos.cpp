#include "drivers/dds/Qos.hpp"

namespace explorb::dds {

std::optional<QosProfile> qosProfileByName(std::string_view name) noexcept {
  if (name == "sensor") return QosProfile::Sensor;
  if (name == "state") return QosProfile::Reliable;
  if (name == "latched") return QosProfile::Latched;
  return std::nullopt;
}

std::string_view qosProfileName(QosProfile p) noexcept {
  switch (p) {
    case QosProfile::Sensor:
      return "sensor";
    case QosProfile::Reliable:
      return "state";
    case QosProfile::Latched:
      return "latched";
  }
  return "?";
}

Qos::Qos(QosProfile profile) : qos_(dds_create_qos()) {
  switch (profile) {
    case QosProfile::Sensor:
      dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::Reliable:
      dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, 10);
      dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::Latched:
      dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
}

}  // namespace explorb::dds
