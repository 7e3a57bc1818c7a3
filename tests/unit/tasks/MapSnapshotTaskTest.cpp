// map_snapshot: a run copies tracking's map for a reader that asked for one, and only then.
// (TrackingTaskTest checks the copy of a map that tracking built.)
#include <gtest/gtest.h>

#include "firmware_app/tasks/MapSnapshotTask.hpp"
#include "tests/unit/tasks/TaskRigs.hpp"

namespace explorb::app {
namespace {

TEST(MapSnapshotTask, CopiesTheMapOnlyWhenAReaderAsked) {
  tasktest::IdleSlam slam;
  MapSnapshotTask task(slam.tracking);
  slam::SnapshotChannel& channel = slam.tracking.snapshots();
  slam::SnapshotChannel::Ptr s;
  task.run(rt::TaskContext{0, 0});
  EXPECT_FALSE(channel.take(s)) << "nobody asked";
  channel.request();
  EXPECT_TRUE(channel.wanted());
  task.run(rt::TaskContext{0, 0});
  EXPECT_FALSE(channel.wanted()) << "served";
  ASSERT_TRUE(channel.take(s));
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->keyframes.empty()) << "tracking has no map yet";
  EXPECT_EQ(s->version, slam.tracking.tracker().map().version());
  task.run(rt::TaskContext{0, 0});
  EXPECT_FALSE(channel.take(s)) << "one copy per request";
}

}  // namespace
}  // namespace explorb::app
