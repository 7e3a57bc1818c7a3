#pragma once
// A consistent copy of the map for readers in other tasks (graph extraction, occupancy mapping,
// telemetry): taken by the map's owner (tracking) at one version and shared read-only, so readers
// never see a half-applied update and tracking never waits for them. Keyframe features are shared,
// not copied (they never change); poses, points and observations are copied, the observations of
// all points into one array (a map of 150,000 points is then a handful of allocations, not one per
// point: map_snapshot's 50 ms at the bookstore's size). The covisibility is not copied: readers
// count shared observations themselves, and walking 1,400 keyframes' covisibility trees was 40 %
// of a snapshot's time on the bookstore's map (perf, live).
//
// SnapshotChannel hands snapshots to one reader: the reader asks (request), the owner takes one at
// its next opportunity (wanted / publish), the reader collects the newest (take). Taking a
// snapshot is O(map): the owner does it only when asked. SnapshotPool recycles the snapshots a
// reader has let go, so a copy of the same size is written into storage already there: no page
// of a fresh 30 MB to fault in and zero, and no allocation once the storage has grown.
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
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
  using Observation = std::pair<int, int>;  // (keyframe, keypoint)
  struct PointView {
    Vec3 Xw{0, 0, 0};
    std::uint32_t first{0}, count{0};  // its observations in `observations`; none: erased
  };
  std::uint64_t version{0}, epoch{0};     // Map::version() and Map::epoch() when it was taken
  std::vector<KeyFrameView> keyframes;    // the keyframes not culled, by id
  std::vector<PointView> points;          // indexed by map point id
  std::vector<Observation> observations;  // every point's, point after point

  [[nodiscard]] std::span<const Observation> observationsOf(const PointView& p) const noexcept {
    return {observations.data() + p.first, p.count};
  }
  // For snapshots built by hand (tests, benchmarks): every point's observations from a list per
  // point (points.size() of them).
  void setObservations(const std::vector<std::vector<Observation>>& perPoint);
};

[[nodiscard]] std::shared_ptr<const MapSnapshot> takeSnapshot(const Map& map);
// The map at its version into `into`, whose storage is reused.
void takeSnapshot(const Map& map, MapSnapshot& into);

// The owner's snapshots, each written again once no reader holds it. A reader's copy is an owning
// pointer like any other; when the last copy goes, its slot is free (the slot itself lives as long
// as any copy, so readers may outlive the pool). With every slot held, a fresh snapshot is taken.
class SnapshotPool {
 public:
  using Ptr = std::shared_ptr<const MapSnapshot>;
  explicit SnapshotPool(std::size_t slots = 4);  // the channel's mailbox and a reader's two at once, and one spare
  [[nodiscard]] Ptr take(const Map& map);

 private:
  struct Slot {
    MapSnapshot snapshot;
    std::atomic<bool> held{false};
  };
  std::vector<std::shared_ptr<Slot>> slots_;
};

class SnapshotChannel {
 public:
  using Ptr = std::shared_ptr<const MapSnapshot>;
  void request() noexcept { wanted_.store(true, std::memory_order_release); }                     // reader
  [[nodiscard]] bool take(Ptr& out) noexcept { return mailbox_.take(out); }                       // reader
  [[nodiscard]] bool wanted() const noexcept { return wanted_.load(std::memory_order_acquire); }  // owner
  void publish(Ptr s) noexcept {                                                                  // owner
    wanted_.store(false, std::memory_order_release);
    mailbox_.publish(std::move(s));
  }

 private:
  std::atomic<bool> wanted_{false};
  rt::Mailbox<Ptr> mailbox_;
};

}  // namespace explorb::slam
