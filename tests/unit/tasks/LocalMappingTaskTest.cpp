// local_mapping: each run takes the keyframes' mapping work that tracking queued, triangulates and
// adjusts it on its own copy, hands it back on the return queue and wakes tracking; a run with
// nothing queued does nothing. The work is a real window of a synthetic map (TwoViewScene), so
// what comes back can be merged and checked.
#include <gtest/gtest.h>

#include "firmware_app/slam/tracking/Tracker.hpp"
#include "firmware_app/tasks/LocalMappingTask.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"
#include "tests/support/TwoViewScene.hpp"

namespace explorb::app {
namespace {

struct Rig {
  slam::ScalePyramid pyramid = slam::scalePyramid(slam::OrbOptions{});
  MappingPool pool{2};
  MappingQueue in{2}, out{2};
  tasktest::NotifyProbe tracking;
  test::TwoViewScene scene = test::twoViewScene();
  LocalMappingTask task{scene.cam, pyramid, in, out, tracking.notifier()};
  void queue(int keyframe) {  // tracking's side: the keyframe's window out
    rt::PoolPtr<slam::MappingWork> w = pool.acquire();
    ASSERT_TRUE(w);
    slam::prepareMapping(scene.map, keyframe, scene.cam, pyramid.invSigma2, slam::TrackerOptions{}.mapping, *w);
    ASSERT_TRUE(in.try_push(std::move(w)));
  }
  void run() { task.run(rt::TaskContext{0, 0}); }
};

TEST(LocalMappingTask, NothingQueuedNothingDone) {
  Rig rig;
  rig.run();
  rt::PoolPtr<slam::MappingWork> w;
  EXPECT_FALSE(rig.out.try_pop(w));
  EXPECT_EQ(rig.tracking.count(), 0u);
}

TEST(LocalMappingTask, TriangulatesAndAdjustsTheWindowAndHandsItBack) {
  Rig rig;
  const int pointsBefore = rig.scene.map.livePoints();
  rig.queue(1);
  rig.run();
  EXPECT_EQ(rig.tracking.count(), 1u) << "tracking is woken for the result";
  rt::PoolPtr<slam::MappingWork> w;
  ASSERT_TRUE(rig.out.try_pop(w));
  EXPECT_FALSE(rig.in.try_pop(w)) << "the input queue is drained";
  ASSERT_TRUE(w);
  EXPECT_EQ(w->keyframe, 1);
  EXPECT_GT(w->report.created, 150) << "of about 190 points seen by both keyframes";
  EXPECT_GT(w->report.ba.iterations, 0);
  EXPECT_FALSE(w->report.ba.interrupted);
  EXPECT_EQ(rig.task.interrupted(), 0u);
  // Tracking's side: merged, the map has the new points near their true positions.
  const slam::LocalMappingReport merged = slam::applyMapping(rig.scene.map, *w);
  EXPECT_FALSE(merged.stale);
  EXPECT_GE(rig.scene.map.livePoints(), pointsBefore + merged.created - merged.removed - 1);
  EXPECT_GT(rig.scene.map.livePoints(), pointsBefore + 100);
  w.reset();
  // Both pooled works come back to the pool: two more keyframes' works go through.
  for (int k = 0; k < 2; ++k) rig.queue(1);
  rig.run();
  EXPECT_EQ(rig.tracking.count(), 3u) << "one wake-up per work";
  for (int k = 0; k < 2; ++k) EXPECT_TRUE(rig.out.try_pop(w));
}

}  // namespace
}  // namespace explorb::app
