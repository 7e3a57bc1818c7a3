// explorb-gs play (issue 22, item 5): one message its topic's type refuses is skipped and counted,
// the playback goes on; a log time far ahead of the one before it is cut to the player's longest
// wait instead of holding the playback until then. A recording written here with McapWriter, played
// onto a loopback participant of the test's own.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/RawTopic.hpp"
#include "drivers/dds/Topics.hpp"
#include "sim_bridge/ground/recording/McapWriter.hpp"
#include "sim_bridge/ground/station/Recording.hpp"

namespace explorb::gs {
namespace {

constexpr std::uint32_t kDomain = 222;

// One rt/clock sample as the recorder stores it: serialized CDR, taken raw from a typed writer.
std::vector<std::uint8_t> clockSample(const dds::Participant& p) {
  const dds::TopicSpec* spec = dds::findTopic("rt/clock");
  auto raw = dds::RawReader::create(p, spec->name, spec->type, spec->qos);
  auto typed = dds::Writer<dds::Clock>::create(p, "rt/clock", spec->qos);
  if (!std::holds_alternative<dds::RawReader>(raw) || !std::holds_alternative<dds::Writer<dds::Clock>>(typed))
    return {};
  dds::Clock c{};
  c.clock.sec = 12;
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < 200 && bytes.empty(); ++i) {
    (void)std::get<dds::Writer<dds::Clock>>(typed).write(c);
    (void)std::get<dds::RawReader>(raw).take([&](const std::vector<std::uint8_t>& b, const auto&) { bytes = b; });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return bytes;
}

TEST(GsPlay, AnUndecodableMessageIsSkippedAndAFarFutureLogTimeDoesNotHoldThePlayback) {
  auto created = dds::Participant::create({kDomain, {}});
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(created)) << std::get<dds::Status>(created).message();
  const dds::Participant& p = std::get<dds::Participant>(created);
  const std::vector<std::uint8_t> good = clockSample(p);
  ASSERT_FALSE(good.empty()) << "no rt/clock sample came back raw";
  const std::vector<std::uint8_t> bad = {0x00, 0x01, 0x7f};  // no CDR sample of any type

  const std::string path =
      (std::filesystem::temp_directory_path() / ("explorb-gs-play-" + std::to_string(::getpid()) + ".mcap")).string();
  McapWriter w;
  ASSERT_EQ(w.open(path), "");
  const std::uint16_t channel = w.addChannel(0, "/clock", "cdr", {{"dds_topic", "rt/clock"}});
  ASSERT_NE(channel, 0);
  constexpr std::uint64_t kS = 1'000'000'000;
  ASSERT_EQ(w.write(channel, 1, 1 * kS, 1 * kS, good.data(), good.size()), "");
  ASSERT_EQ(w.write(channel, 2, 1 * kS + 1000, 1 * kS, bad.data(), bad.size()), "");
  ASSERT_EQ(w.write(channel, 3, 2 * kS, 2 * kS, good.data(), good.size()), "");
  ASSERT_EQ(w.write(channel, 4, 2 * kS + 1'000'000'000'000'000'000ULL, 3 * kS, good.data(), good.size()),
            "");  // +31 years
  ASSERT_EQ(w.close(), "");

  const std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();
  const PlayResult r = play(p, path, PlayOptions{.rate = 100.0}, stop);  // the cut gap: 10 s / 100
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::remove(path);
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.messages, 3u) << "the messages on either side of the bad one were played";
  EXPECT_EQ(r.undecodable, 1u);
  EXPECT_EQ(r.gapsCut, 1u);
  EXPECT_LT(took, 5.0) << "the far-future log time held the playback";
}

}  // namespace
}  // namespace explorb::gs
