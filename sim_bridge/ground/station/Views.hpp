#pragma once
// explorb-gs watch, snapshot and command.
#include <atomic>
#include <string>
#include <utility>

#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Types.hpp"

namespace explorb::gs {

// A live view of state, timing and health: redrawn in place on a terminal, appended as plain text
// otherwise. Runs until `stop` or `seconds` (0 = until stop). Returns an error text or empty.
std::string watch(const dds::Participant& p, double seconds, const std::atomic<bool>& stop);

struct SnapshotResult {
  static SnapshotResult failed(std::string e) {
    SnapshotResult r;
    r.error = std::move(e);
    return r;
  }
  std::string error;
  std::string png;  // written file
  bool map{false}, graph{false}, frontiers{false};
};
// Waits up to `seconds` for the latest map, pose graph and frontiers, draws them into DIR/snapshot.png
// (placeholders for what did not arrive).
SnapshotResult snapshot(const dds::Participant& p, const std::string& dir, double seconds);

struct CommandResult {
  static CommandResult failed(std::string e) {
    CommandResult r;
    r.error = std::move(e);
    return r;
  }
  std::string error;
  bool delivered{false};  // a robot's reader acknowledged it
};
CommandResult sendCommand(const dds::Participant& p, dds::CommandKind kind, double waitSeconds);

}  // namespace explorb::gs
