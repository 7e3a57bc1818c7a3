// The participant's configuration: embedded, then the deployment XML, then CYCLONEDDS_URI; and
// clear errors for a bad domain or a bad configuration.
#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Qos.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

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
  unsetenv("CYCLONEDDS_URI");
  const auto r = Participant::create({198, {}});
  ASSERT_TRUE(std::holds_alternative<Participant>(r)) << std::get<Status>(r).message();
  EXPECT_GT(std::get<Participant>(r).get(), 0);
  const Network n = std::get<Participant>(r).network();
  EXPECT_TRUE(n.loopbackOnly()) << n.describe();
  EXPECT_EQ(n.describe(), "interfaces lo (127.0.0.1); peers 127.0.0.1; no multicast");
  const auto again = Participant::create({198, {}});  // the domain exists already in this process
  ASSERT_TRUE(std::holds_alternative<Participant>(again));
  EXPECT_EQ(std::get<Participant>(again).network().describe(), n.describe()) << "the domain's, kept from its creation";
}

TEST(DdsParticipant, APeerBeyondLoopbackIsWhatTheDomainEndsUpWith) {
  setenv("CYCLONEDDS_URI", "<Discovery><Peers><Peer address=\"192.0.2.7\"/></Peers></Discovery>", 1);
  const auto r = Participant::create({197, {}});
  unsetenv("CYCLONEDDS_URI");
  ASSERT_TRUE(std::holds_alternative<Participant>(r)) << std::get<Status>(r).message();
  const Network n = std::get<Participant>(r).network();
  ASSERT_TRUE(n.known);
  EXPECT_FALSE(n.loopbackOnly());
  EXPECT_EQ(n.peers, (std::vector<std::string>{"127.0.0.1", "192.0.2.7"}));
}

TEST(DdsParticipant, AConfigurationWithItsOwnTracingLeavesTheNetworkUnknown) {
  setenv("CYCLONEDDS_URI", "<Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>", 1);
  const auto r = Participant::create({196, {}});
  unsetenv("CYCLONEDDS_URI");
  ASSERT_TRUE(std::holds_alternative<Participant>(r)) << std::get<Status>(r).message();
  EXPECT_FALSE(std::get<Participant>(r).network().known);
  EXPECT_FALSE(std::get<Participant>(r).network().loopbackOnly());
}

// Lines as Cyclone DDS 0.10.2 writes them (ddsperf with the config category traced).
TEST(DdsNetworkTrace, ReadsTheSelectedInterfacesTheirAddressesAndThePeers) {
  const Network lo = parseNetworkTrace(
      "1798061698.272516 [240]    ddsperf: interfaces: lo udp/127.0.0.1(q1) eth0 udp/192.0.2.2(q9)\n"
      "1798061698.272522 [240]    ddsperf: selected interfaces: lo (index 1 priority 2)\n"
      "1798061698.272560 [240]    ddsperf: ownip: udp/127.0.0.1\n"
      "1798061698.272570 [240]    ddsperf: SPDP MC: udp/239.255.0.1\n"
      "1798061698.272856 [240]    ddsperf: add_peer_addresses: add udp/127.0.0.1:67410, :67412, :67414\n");
  EXPECT_TRUE(lo.known);
  EXPECT_TRUE(lo.loopbackOnly());
  EXPECT_EQ(lo.describe(), "interfaces lo (127.0.0.1); peers 127.0.0.1; no multicast");
  const Network both = parseNetworkTrace(
      "x: selected interfaces: lo (index 1 priority 2), eth0 (index 4 priority 0)\n"
      "x: ownip: udp/127.0.0.1, udp/192.0.2.2\n"
      "x: Multicast Ports: discovery 57400 data 57401 \n"
      "x: add_peer_addresses: add udp6/[::1]:7410, :7412\n");
  EXPECT_FALSE(both.loopbackOnly());
  EXPECT_EQ(both.describe(), "interfaces lo, eth0 (127.0.0.1, 192.0.2.2); peers ::1; multicast");
  EXPECT_FALSE(parseNetworkTrace("x: udp initialized\n").known);
  EXPECT_FALSE(parseNetworkTrace("").loopbackOnly()) << "nothing known is not loopback";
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
