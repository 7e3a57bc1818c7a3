// Configuration and command-line errors: each names the entry and what was expected.
#include <gtest/gtest.h>

#include <variant>

#include "firmware_app/app/CommandLine.hpp"
#include "firmware_app/config/ConfigLoader.hpp"

namespace explorb::app {
namespace {

std::string errorOf(const std::string& yaml) {
  const auto r = parseConfig(yaml, "test.yaml");
  const auto* e = std::get_if<ConfigError>(&r);
  return e == nullptr ? std::string("<no error>") : e->message;
}

Options optionsOf(const std::string& yaml) {
  const auto r = parseConfig(yaml, "test.yaml");
  EXPECT_TRUE(std::holds_alternative<Options>(r)) << errorOf(yaml);
  return std::holds_alternative<Options>(r) ? std::get<Options>(r) : Options{};
}

TEST(Config, EmptyFileGivesDefaults) {
  const Options o = optionsOf("");
  EXPECT_DOUBLE_EQ(o.run.durationS, 3.0);
  EXPECT_TRUE(o.realtime.lockMemory);
  EXPECT_EQ(o.slam.orb.features, 1000);
}

TEST(Config, ReadsEveryEntry) {
  const Options o = optionsOf(
      "run: {duration_s: 1.5}\n"
      "realtime: {lock_memory: false, prefault_heap_mib: 0, sched_fifo: false, cpu_affinity: false,"
      " cpu_latency_qos: false}\n"
      "dds: {domain_id: 42, deployment_xml: '<CycloneDDS/>'}\n"
      "camera: {width: 320}\n");
  EXPECT_EQ(o.dds.domainId, 42u);
  EXPECT_EQ(o.dds.deploymentXml, "<CycloneDDS/>");
  EXPECT_DOUBLE_EQ(o.run.durationS, 1.5);
  EXPECT_FALSE(o.realtime.lockMemory);
  EXPECT_EQ(o.realtime.prefaultHeapMiB, 0u);
  EXPECT_FALSE(o.realtime.schedFifo);
  EXPECT_FALSE(o.realtime.cpuAffinity);
  EXPECT_FALSE(o.realtime.cpuLatencyQos);
  EXPECT_EQ(o.camera.width, 320);
}

TEST(Config, ShippedFileIsValidAndHoldsTheDefaults) {
  const auto r = loadConfigFile(std::string(EXPLORB_SOURCE_DIR) + "/firmware_app/config/explorb.yaml");
  ASSERT_TRUE(std::holds_alternative<Options>(r));
  const Options& o = std::get<Options>(r);
  const Options d;
  EXPECT_DOUBLE_EQ(o.run.durationS, d.run.durationS);
  EXPECT_EQ(o.realtime.prefaultHeapMiB, d.realtime.prefaultHeapMiB);
  EXPECT_EQ(o.camera.width, d.camera.width);
  EXPECT_DOUBLE_EQ(o.camera.baseline, d.camera.baseline);
  EXPECT_EQ(o.slam.orb.features, d.slam.orb.features);
  EXPECT_FLOAT_EQ(o.slam.orb.scaleFactor, d.slam.orb.scaleFactor);
  EXPECT_EQ(o.slam.orb.fastMinThreshold, d.slam.orb.fastMinThreshold);
}

TEST(Config, ShippedSimulationFileIsValid) {
  const auto r = loadConfigFile(std::string(EXPLORB_SOURCE_DIR) + "/firmware_app/config/explorb-sim.yaml");
  ASSERT_TRUE(std::holds_alternative<Options>(r)) << std::get<ConfigError>(r).message;
  const Options& o = std::get<Options>(r);
  EXPECT_EQ(o.can.transport, CanTransport::Udp);
  EXPECT_TRUE(o.slam.enabled);
  EXPECT_EQ(o.clock.source, ClockSource::RtClock);
  EXPECT_EQ(o.mission.mode, MissionMode::Route);
}

TEST(Config, UnknownSectionAndKeyAreNamedWithTheAlternatives) {
  EXPECT_EQ(errorOf("rum: {duration_s: 1}\n"),
            "test.yaml: unknown section 'rum'; expected one of: run, realtime, dds, can, slam, camera, clock, mission");
  EXPECT_EQ(errorOf("realtime: {lock_memroy: true}\n"),
            "test.yaml: unknown key 'realtime.lock_memroy'; realtime accepts: lock_memory, "
            "prefault_heap_mib, sched_fifo, cpu_affinity, cpu_latency_qos");
}

TEST(Config, WrongTypesAreNamed) {
  EXPECT_EQ(errorOf("run: {duration_s: soon}\n"),
            "test.yaml: run.duration_s: expected a number in 0..86400 (s), got \"soon\"");
  EXPECT_EQ(errorOf("realtime: {lock_memory: 1}\n"),
            "test.yaml: realtime.lock_memory: expected true or false, got \"1\"");
  EXPECT_EQ(errorOf("run: {duration_s: true}\n"),
            "test.yaml: run.duration_s: expected a number in 0..86400 (s), got \"true\"");
  EXPECT_EQ(errorOf("can: {left_node: [1, 2]}\n"),
            "test.yaml: can.left_node: expected an integer in 1..127, got a list");
  EXPECT_EQ(errorOf("run: 5\n"),
            "test.yaml: run: expected a mapping of keys (duration_s, output_dir, finish_timeout_s), got \"5\"");
  EXPECT_EQ(errorOf("- a\n- b\n"),
            "test.yaml: expected a mapping of sections (run, realtime, dds, can, slam, camera, clock, mission), "
            "got a list");
}

// YAML allows keys that are lists or mappings and keys given twice: each is an error naming where.
TEST(Config, KeysThatAreNotNamesOrAreGivenTwiceAreNamed) {
  EXPECT_EQ(errorOf("? [a]\n: 1\n"), "test.yaml: the top level: expected a key name, got a list at line 1");
  EXPECT_EQ(errorOf("run:\n  ? {a: 1}\n  : 2\n"), "test.yaml: run: expected a key name, got a mapping at line 2");
  EXPECT_EQ(errorOf("slam:\n  orb:\n    ? [x]\n    : 1\n"),
            "test.yaml: slam.orb: expected a key name, got a list at line 3");
  EXPECT_EQ(errorOf("run:\n  duration_s: 1\n  duration_s: 2\n"),
            "test.yaml: run.duration_s: given twice (lines 2 and 3); expected each key once");
  EXPECT_EQ(errorOf("run: {duration_s: 1}\ncan: {left_node: 1}\nrun: {duration_s: 2}\n"),
            "test.yaml: run: given twice (lines 1 and 3); expected each key once");
}

TEST(Config, AFolderIsNotAConfigurationFile) {
  const auto r = loadConfigFile(EXPLORB_SOURCE_DIR "/firmware_app/config");
  const auto* e = std::get_if<ConfigError>(&r);
  ASSERT_NE(e, nullptr) << "a folder was read as an empty configuration";
  EXPECT_EQ(e->message, EXPLORB_SOURCE_DIR
            "/firmware_app/config: is a folder, not a configuration file (expected a readable YAML file)");
}

TEST(Config, OutOfRangeAndNonIntegerAreNamed) {
  EXPECT_EQ(errorOf("realtime: {prefault_heap_mib: 5000}\n"),
            "test.yaml: realtime.prefault_heap_mib: expected an integer in 0..4096 (MiB), got \"5000\"");
  EXPECT_EQ(errorOf("can: {left_node: 2.5}\n"), "test.yaml: can.left_node: expected an integer in 1..127, got \"2.5\"");
  EXPECT_EQ(errorOf("run: {duration_s: -1}\n"),
            "test.yaml: run.duration_s: expected a number in 0..86400 (s), got \"-1\"");
  EXPECT_EQ(errorOf("run: {duration_s: .nan}\n"),
            "test.yaml: run.duration_s: expected a number in 0..86400 (s), got \".nan\"");
}

TEST(Config, DdsEntriesAreChecked) {
  EXPECT_EQ(errorOf("dds: {domain_id: 300}\n"), "test.yaml: dds.domain_id: expected an integer in 0..232, got \"300\"");
  EXPECT_EQ(errorOf("dds: {deployment_xml: [a]}\n"),
            "test.yaml: dds.deployment_xml: expected a string of at most 65536 characters, got a list");
}

TEST(Config, CanEntriesAreChecked) {
  EXPECT_EQ(errorOf("can: {transport: ethercat}\n"),
            "test.yaml: can.transport: expected one of none, udp, socketcan, got \"ethercat\"");
  EXPECT_EQ(errorOf("can: {left_node: 128}\n"), "test.yaml: can.left_node: expected an integer in 1..127, got \"128\"");
  EXPECT_EQ(errorOf("can: {udp_local_port: 0}\n"),
            "test.yaml: can.udp_local_port: expected an integer in 1..65535, got \"0\"");
  const auto ok = parseConfig("can: {transport: udp, udp_remote_port: 21001}\n", "test.yaml");
  ASSERT_TRUE(std::holds_alternative<Options>(ok));
  EXPECT_EQ(std::get<Options>(ok).can.transport, CanTransport::Udp);
  EXPECT_EQ(std::get<Options>(ok).can.udpRemotePort, 21001u);
}

TEST(Config, MissionAndClockEntriesAreChecked) {
  EXPECT_EQ(errorOf("mission: {mode: explore}\n"),
            "test.yaml: mission.mode: expected one of none, route, got \"explore\"");
  EXPECT_EQ(errorOf("clock: {source: gps}\n"),
            "test.yaml: clock.source: expected one of monotonic, rt_clock, got \"gps\"");
  EXPECT_EQ(errorOf("mission: {max_linear: 3}\n"),
            "test.yaml: mission.max_linear: expected a number in 0.01..2 (m/s), got \"3\"");
  const auto ok = parseConfig(
      "run: {output_dir: /tmp/r}\nclock: {source: rt_clock}\n"
      "mission: {mode: route, route: r.yaml, start_yaw: 3.14159}\n",
      "test.yaml");
  ASSERT_TRUE(std::holds_alternative<Options>(ok));
  const Options& o = std::get<Options>(ok);
  EXPECT_EQ(o.run.outputDir, "/tmp/r");
  EXPECT_EQ(o.clock.source, ClockSource::RtClock);
  EXPECT_EQ(o.mission.mode, MissionMode::Route);
  EXPECT_EQ(o.mission.route, "r.yaml");
  EXPECT_DOUBLE_EQ(o.mission.startYaw, 3.14159);
}

TEST(Config, SlamEntriesAreChecked) {
  EXPECT_EQ(errorOf("slam: {enabled: maybe}\n"), "test.yaml: slam.enabled: expected true or false, got \"maybe\"");
  EXPECT_EQ(errorOf("camera: {fx: 0}\n"), "test.yaml: camera.fx: expected a number in 1..100000 (px), got \"0\"");
  const auto ok = parseConfig("slam: {enabled: true}\ncamera: {cx: 320}\n", "test.yaml");
  ASSERT_TRUE(std::holds_alternative<Options>(ok));
  EXPECT_TRUE(std::get<Options>(ok).slam.enabled);
  EXPECT_EQ(std::get<Options>(ok).camera.cx, 320.0);
  EXPECT_EQ(std::get<Options>(ok).camera.fx, 525.0);
}

TEST(Config, OrbSettingsAreOneNestedEntryEach) {
  const Options o = optionsOf(
      "slam:\n  orb: {features: 500, scale_factor: 1.5, levels: 6, fast_threshold: 12,"
      " fast_min_threshold: 5}\ncamera: {width: 320, height: 240, baseline: 0.1}\n");
  EXPECT_EQ(o.slam.orb.features, 500);
  EXPECT_FLOAT_EQ(o.slam.orb.scaleFactor, 1.5F);
  EXPECT_EQ(o.slam.orb.levels, 6);
  EXPECT_EQ(o.slam.orb.fastThreshold, 12);
  EXPECT_EQ(o.slam.orb.fastMinThreshold, 5);
  EXPECT_EQ(o.camera.width, 320);
  EXPECT_EQ(o.camera.height, 240);
  EXPECT_DOUBLE_EQ(o.camera.baseline, 0.1);
  EXPECT_EQ(errorOf("slam: {orb: {features: 10}}\n"),
            "test.yaml: slam.orb.features: expected an integer in 50..20000 (keypoints per frame), got \"10\"");
  EXPECT_EQ(
      errorOf("slam: {orb: {octaves: 3}}\n"),
      "test.yaml: unknown key 'slam.orb.octaves'; slam.orb accepts: features, scale_factor, levels, fast_threshold,"
      " fast_min_threshold");
  EXPECT_EQ(errorOf("slam: {colour: 1}\n"),
            "test.yaml: unknown key 'slam.colour'; slam accepts: enabled, orb, vocabulary, wheel_odometry");
  EXPECT_EQ(errorOf("slam: {orb: {fast_threshold: 5, fast_min_threshold: 9}}\n"),
            "test.yaml: slam.orb.fast_min_threshold: expected at most slam.orb.fast_threshold (5), got 9");
}

TEST(Config, BrokenYamlNamesTheLine) {
  const std::string e = errorOf("run:\n  duration_s: [1\n");
  EXPECT_EQ(e.rfind("test.yaml: not valid YAML at line ", 0), 0u) << e;
}

TEST(Config, KeysThatAreNotNamesAreNamed) {
  // Valid YAML (complex keys), found by tests/fuzz (fuzz_config): it threw out of parseConfig.
  EXPECT_EQ(errorOf("? [run, dds]\n: {duration_s: 1}\n"),
            "test.yaml: the top level: expected a key name, got a list at line 1");
  EXPECT_EQ(errorOf("run: {? {a: 1} : 2}\n"), "test.yaml: run: expected a key name, got a mapping at line 1");
}

TEST(Config, MissingFileIsNamed) {
  const auto r = loadConfigFile("/nonexistent/explorb.yaml");
  ASSERT_TRUE(std::holds_alternative<ConfigError>(r));
  EXPECT_EQ(std::get<ConfigError>(r).message,
            "/nonexistent/explorb.yaml: cannot open the configuration file (expected a readable YAML file)");
}

TEST(CommandLine, ParsesAndRejects) {
  const auto ok = parseCommandLine({"--config", "x.yaml", "--self-check", "--duration", "2.5"});
  ASSERT_TRUE(std::holds_alternative<CommandLine>(ok));
  const CommandLine& cl = std::get<CommandLine>(ok);
  EXPECT_EQ(cl.configPath, "x.yaml");
  EXPECT_TRUE(cl.selfCheck);
  EXPECT_DOUBLE_EQ(*cl.durationS, 2.5);

  auto error = [](std::vector<std::string> args) {
    const auto r = parseCommandLine(args);
    return std::holds_alternative<UsageError>(r) ? std::get<UsageError>(r).message : "<no error>";
  };
  EXPECT_EQ(error({"--frobnicate"}), "unknown argument \"--frobnicate\" (see --help)");
  EXPECT_EQ(error({"--config"}), "--config needs a FILE argument");
  EXPECT_EQ(error({"--duration", "abc"}), "--duration: expected a number of seconds in 0..86400, got \"abc\"");
  EXPECT_EQ(error({"--duration", "-3"}), "--duration: expected a number of seconds in 0..86400, got \"-3\"");
}

}  // namespace
}  // namespace explorb::app
