#pragma once
// explorb-gs record / play: every topic of the topic table, as serialized CDR, into and out of an
// MCAP file with the ROS 2 profile (readable by Foxglove and rosbag2).
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>

#include "drivers/dds/Participant.hpp"

namespace explorb::gs {

struct RecordResult {
  static RecordResult failed(std::string e) {
    RecordResult r;
    r.error = std::move(e);
    return r;
  }
  std::string error;  // empty on success
  std::uint64_t messages{0};
  std::uint32_t topicsWithData{0};
};

// Records until `stop` is set or `seconds` pass (0 = until stop). Log time = receive time,
// publish time = the writer's source timestamp, both in ns since the Unix epoch.
RecordResult record(const dds::Participant& p, const std::string& path, double seconds, const std::atomic<bool>& stop);

struct PlayOptions {
  double rate{1.0};            // 2 = twice as fast; 0 = as fast as possible
  double waitForReaders{0.0};  // s to wait, before playing, for a reader on every recorded topic
};
struct PlayResult {
  static PlayResult failed(std::string e) {
    PlayResult r;
    r.error = std::move(e);
    return r;
  }
  std::string error;
  std::uint64_t messages{0};
  std::uint32_t skippedChannels{0};  // topics the table does not know
  std::uint64_t undecodable{0};      // messages the topic's type refused (skipped: the playback goes on)
  std::uint64_t gapsCut{0};          // waits cut to kMaxGap (a log time far ahead of, or before, the last)
};
PlayResult play(const dds::Participant& p, const std::string& path, const PlayOptions& options,
                const std::atomic<bool>& stop);

}  // namespace explorb::gs
