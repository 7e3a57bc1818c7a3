#pragma once
// A consistent copy of the map for readers in other tasks (graph extraction, occupancy mapping,
// telemetry): taken by the map's owner (tracking) at one version and shared read-only, so readers
// never see a half-applied update and tracking never waits for them. Keyframe features are shared,
// not copied (they never change); poses, points and observations are copied.
//
// SnapshotChannel hands snapshots to one reader: the reader asks (request), the owner takes one at
// its next opportunity (wanted / publish), the reader collects the newest (take). Taking a
// snapshot is O(map) and allocates: the owner does it only when asked.
#include <atomic>
#include <cstdint>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "firmware_app/slam/map/Map.hpp"
#include "realtime/queues/Mailbox.hpp"

namespace explorb::slam {

struct MapSnapshot {
  struct KeyFrameView {
    int id{0};
    double stamp{0};
    SE3 Tcw{SE3::Identity()};
    int parent{-1};
    std::shared_ptr<const Frame> features;
    std::vector<int> points;  // map point per keypoint, -1 = none
  };
  struct PointView {
    Vec3 Xw{0, 0, 0};
    std::vector<std::pair<int, int>> observations;  // (keyframe, keypoint); empty: erased
  };
  std::uint64_t version{0};
  std::vector<KeyFrameView> keyframes;                // the keyframes not culled, by id
  std::vector<PointView> points;                      // indexed by map point id
  std::vector<std::tuple<int, int, int>> covisibility;  // (a, b, shared points), a < b
};

[[nodiscard]] std::shared_ptr<const MapSnapshot> takeSnapshot(const Map& map);

class SnapshotChannel {
 public:
  using Ptr = std::shared_ptr<const MapSnapshot>;
  void request() noexcept { wanted_.store(true, std::memory_order_release); }  // reader
  [[nodiscard]] bool take(Ptr& out) noexcept { return mailbox_.take(out); }    // reader
  [[nodiscard]] bool wanted() const noexcept { return wanted_.load(std::memory_order_acquire); }  // owner
  void publish(Ptr s) noexcept {                                                // owner
    wanted_.store(false, std::memory_order_release);
    mailbox_.publish(std::move(s));
  }

 private:
  std::atomic<bool> wanted_{false};
  rt::Mailbox<Ptr> mailbox_;
};

}  // namespace explorb::slam
