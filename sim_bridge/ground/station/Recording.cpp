#include "sim_bridge/ground/station/Recording.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "drivers/dds/RawTopic.hpp"
#include "drivers/dds/Topics.hpp"
#include "drivers/dds/Types.hpp"
#include "sim_bridge/ground/station/Schemas.hpp"
#include "sim_bridge/ground/recording/McapReader.hpp"
#include "sim_bridge/ground/recording/McapWriter.hpp"

namespace explorb::gs {
namespace {

std::uint64_t epochNowNs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace

RecordResult record(const dds::Participant& p, const std::string& path, double seconds, const std::atomic<bool>& stop) {
  RecordResult result;
  McapWriter out;
  if (std::string e = out.open(path); !e.empty()) return RecordResult::failed(e);
  struct Channel {
    dds::RawReader reader;
    std::uint16_t id;
    std::uint32_t sequence{0};
    bool any{false};
  };
  std::vector<std::unique_ptr<Channel>> channels;
  for (const dds::TopicSpec& t : dds::kTopics) {
    auto r = dds::RawReader::create(p, t.name, t.type, t.qos);
    if (auto* s = std::get_if<dds::Status>(&r)) return RecordResult::failed(s->message());
    const std::string rosType = dds::rosTypeName(t.type);
    const std::uint16_t schema = out.addSchema(rosType, "ros2msg", ros2MsgSchema(rosType));
    const std::uint16_t channel =
        out.addChannel(schema, "/" + std::string(t.name.substr(3)), "cdr", {{"dds_topic", std::string(t.name)}});
    if (schema == 0 || channel == 0)
      return RecordResult::failed("cannot add schema or channel for " + std::string(t.name));
    channels.push_back(std::make_unique<Channel>(Channel{std::move(std::get<dds::RawReader>(r)), channel}));
  }
  const auto start = std::chrono::steady_clock::now();
  while (!stop.load() &&
         (seconds <= 0 || std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds))) {
    for (auto& c : channels) {
      std::string writeError;
      auto taken = c->reader.take([&](const std::vector<std::uint8_t>& bytes, const dds_sample_info_t& info) {
        const auto publish =
            info.source_timestamp > 0 ? static_cast<std::uint64_t>(info.source_timestamp) : epochNowNs();
        if (std::string e = out.write(c->id, c->sequence++, epochNowNs(), publish, bytes.data(), bytes.size());
            !e.empty()) {
          writeError = e;
        }
        c->any = true;
        ++result.messages;
      });
      if (auto* s = std::get_if<dds::Status>(&taken)) return RecordResult::failed(s->message());
      if (!writeError.empty()) return RecordResult::failed(writeError);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  for (const auto& c : channels) result.topicsWithData += c->any ? 1 : 0;
  result.error = out.close();
  return result;
}

PlayResult play(const dds::Participant& p, const std::string& path, const PlayOptions& options,
                const std::atomic<bool>& stop) {
  PlayResult result;
  McapReader in;
  if (std::string e = in.open(path); !e.empty()) return PlayResult::failed(e);
  std::map<std::uint16_t, std::unique_ptr<dds::RawWriter>> writers;
  for (const auto& [id, channel] : in.channels()) {
    const auto meta = channel.metadata.find("dds_topic");
    const std::string topic = meta != channel.metadata.end() ? meta->second : "rt" + channel.topic;
    const dds::TopicSpec* spec = dds::findTopic(topic);
    if (spec == nullptr || channel.messageEncoding != "cdr") {
      ++result.skippedChannels;
      continue;
    }
    auto w = dds::RawWriter::create(p, spec->name, spec->type, spec->qos);
    if (auto* s = std::get_if<dds::Status>(&w)) return PlayResult::failed(s->message());
    writers[id] = std::make_unique<dds::RawWriter>(std::move(std::get<dds::RawWriter>(w)));
  }
  const auto waitUntil = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.waitForReaders);
  for (bool all = false; !all && std::chrono::steady_clock::now() < waitUntil && !stop.load();) {
    all = true;
    for (const auto& [id, w] : writers) all = all && w->matchedReaders() > 0;
    if (!all) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Each message is due its log time's step from the previous one after the previous one was due
  // (over `rate`). A step longer than kMaxGap, or back in time, is a clock that jumped or a log
  // time that is wrong, not a pause to keep: it is cut to kMaxGap (and counted), so that no log
  // time can hold the playback (one stamped years ahead once slept until then). The wait looks at
  // `stop` every 100 ms.
  constexpr std::uint64_t kMaxGapNs = 10'000'000'000;  // 10 s
  McapReader::Message m;
  std::optional<std::uint64_t> lastLog;
  auto due = std::chrono::steady_clock::now();
  while (!stop.load() && in.next(m)) {
    if (options.rate > 0 && lastLog) {
      std::uint64_t step = m.logTimeNs >= *lastLog ? m.logTimeNs - *lastLog : kMaxGapNs + 1;
      if (step > kMaxGapNs) {
        step = kMaxGapNs;
        ++result.gapsCut;
      }
      due += std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(step) / options.rate));
      while (!stop.load() && std::chrono::steady_clock::now() < due) {
        std::this_thread::sleep_until(std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
      }
    }
    lastLog = m.logTimeNs;
    const auto it = writers.find(m.channelId);
    if (it == writers.end()) continue;
    if (dds::Status s = it->second->write(m.data.data(), m.data.size()); !s.ok()) {
      ++result.undecodable;  // one bad message is not the recording: skip it, count it, go on
      continue;
    }
    ++result.messages;
  }
  if (!in.error().empty()) result.error = in.error();
  return result;
}

}  // namespace explorb::gs
