// The participant's configuration: embedded, then the deployment XML, then CYCLONEDDS_URI; and
// clear errors for a bad domain or a bad configuration.
#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Qos.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace explorb::dds {
namespace {

TEST(DdsParticipant, ConfigurationLayersInOrder) {
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(configurationFor({0, {}}), embeddedConfig());
  EXPECT_EQ(configurationFor({0, "file:///etc/robot.xml"}), std::string(embeddedConfig()) + ",file:///etc/robot.xml");
  setenv("CYCLONEDDS_URI", "<Tracing/>", 1);
  EXPECT_EQ(configurationFor({0, "file:///etc/robot.xml"}),
            std::string(embeddedConfig()) + ",file:///etc/robot.xml,<Tracing/>");
  unsetenv("CYCLONEDDS_URI");
  EXPECT_NE(std::string(embeddedConfig()).find("<NetworkInterface name=\"lo\"/>"), std::string::npos)
      << "localhost-only by default";
}

TEST(DdsParticipant, RejectsAnOutOfRangeDomain) {
  const auto r = Participant::create({300, {}});
  ASSERT_TRUE(std::holds_alternative<Status>(r));
  EXPECT_EQ(std::get<Status>(r).message(), "domain id 300 (expected 0..232): Bad Parameter");
}

TEST(DdsParticipant, BadDeploymentXmlIsReportedWithCyclonesText) {
  const auto r = Participant::create(
      {199, "<CycloneDDS><Domain><General><NoSuchElement>1</NoSuchElement></General></Domain></CycloneDDS>"});
  ASSERT_TRUE(std::holds_alternative<Status>(r));
  EXPECT_EQ(
      std::get<Status>(r).message().rfind("create DDS domain 199 (check the deployment XML and CYCLONEDDS_URI): ", 0),
      0u)
      << std::get<Status>(r).message();
}

TEST(DdsParticipant, CreatesOnLoopback) {
  const auto r = Participant::create({198, {}});
  ASSERT_TRUE(std::holds_alternative<Participant>(r)) << std::get<Status>(r).message();
  EXPECT_GT(std::get<Participant>(r).get(), 0);
  const auto again = Participant::create({198, {}});  // the domain exists already in this process
  EXPECT_TRUE(std::holds_alternative<Participant>(again));
}

}  // namespace
}  // namespace explorb::dds

namespace explorb::dds {
namespace {

TEST(DdsQos, ProfilesByNameCarryTheirPolicies) {
  EXPECT_EQ(qosProfileByName("sensor"), QosProfile::Sensor);
  EXPECT_EQ(qosProfileByName("state"), QosProfile::Reliable);
  EXPECT_EQ(qosProfileByName("latched"), QosProfile::Latched);
  EXPECT_FALSE(qosProfileByName("fast").has_value());
  for (QosProfile p : {QosProfile::Sensor, QosProfile::Reliable, QosProfile::Latched}) {
    EXPECT_EQ(qosProfileByName(qosProfileName(p)), p);
  }
  struct Expected {
    QosProfile profile;
    dds_reliability_kind_t reliability;
    int32_t depth;
    dds_durability_kind_t durability;
  };
  for (const Expected& e :
       {Expected{QosProfile::Sensor, DDS_RELIABILITY_BEST_EFFORT, 1, DDS_DURABILITY_VOLATILE},
        Expected{QosProfile::Reliable, DDS_RELIABILITY_RELIABLE, 10, DDS_DURABILITY_VOLATILE},
        Expected{QosProfile::Latched, DDS_RELIABILITY_RELIABLE, 1, DDS_DURABILITY_TRANSIENT_LOCAL}}) {
    const Qos q(e.profile);
    dds_reliability_kind_t rel{};
    dds_history_kind_t hist{};
    int32_t depth = 0;
    dds_durability_kind_t dur{};
    ASSERT_TRUE(dds_qget_reliability(q.get(), &rel, nullptr));
    ASSERT_TRUE(dds_qget_history(q.get(), &hist, &depth));
    ASSERT_TRUE(dds_qget_durability(q.get(), &dur));
    EXPECT_EQ(rel, e.reliability) << qosProfileName(e.profile);
    EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(depth, e.depth) << qosProfileName(e.profile);
    EXPECT_EQ(dur, e.durability) << qosProfileName(e.profile);
  }
}

}  // namespace
}  // namespace explorb::dds
