// The participant's configuration: embedded, then the deployment XML, then CYCLONEDDS_URI; and
// clear errors for a bad domain or a bad configuration.
#include "drivers/dds/Participant.hpp"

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
  const auto r = Participant::create({199, "<CycloneDDS><Domain><General><NoSuchElement>1</NoSuchElement></General></Domain></CycloneDDS>"});
  ASSERT_TRUE(std::holds_alternative<Status>(r));
  EXPECT_EQ(std::get<Status>(r).message().rfind("create DDS domain 199 (check the deployment XML and CYCLONEDDS_URI): ", 0), 0u)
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
