// loop_closing: a loop candidate queued by tracking is verified (here: refused, its keyframes
// share no words) and handed back; a global BA is first copied from its map snapshot in a run of
// its own (the task notifies itself for the next), then adjusted and handed back, tracking woken.
#include <gtest/gtest.h>

#include "firmware_app/slam/features/ScalePyramid.hpp"
#include "firmware_app/slam/mapping/LocalMapping.hpp"
#include "firmware_app/tasks/LoopClosingTask.hpp"
#include "firmware_app/topology/TaskTable.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"
#include "tests/support/TwoViewScene.hpp"

namespace explorb::app {
namespace {

struct Rig {
  slam::ScalePyramid pyramid = slam::scalePyramid(slam::OrbOptions{});
  LoopPool pool{2};
  LoopQueue in{2}, out{2};
  tasktest::NotifyProbe tracking, self;
  test::TwoViewScene scene = test::twoViewScene();
  LoopClosingTask task{
      scene.cam, pyramid.invSigma2, in, out, tracking.notifier(), self.notifier(), table::budgetOf("loop_closing")};
  Rig() {  // the map as local mapping leaves it: the far points triangulated and adjusted
    slam::BundleAdjuster adjuster;
    (void)slam::localMapping(scene.map, 1, scene.cam, pyramid.scales, pyramid.invSigma2, adjuster);
  }
  void run() { task.run(rt::TaskContext{0, 0}); }
};

TEST(LoopClosingTask, NothingQueuedNothingDone) {
  Rig rig;
  rig.run();
  rt::PoolPtr<LoopJob> job;
  EXPECT_FALSE(rig.out.try_pop(job));
  EXPECT_EQ(rig.tracking.count() + rig.self.count(), 0u);
}

TEST(LoopClosingTask, ACandidateWithoutSharedWordsIsRefusedAndHandedBack) {
  Rig rig;
  rt::PoolPtr<LoopJob> job = rig.pool.acquire();
  ASSERT_TRUE(job);
  job->globalBa = false;
  slam::prepareLoop(rig.scene.map, 1, {0}, slam::LoopClosingOptions{}, job->loop);
  ASSERT_TRUE(rig.in.try_push(std::move(job)));
  rig.run();
  EXPECT_EQ(rig.tracking.count(), 1u);
  EXPECT_EQ(rig.self.count(), 0u);
  ASSERT_TRUE(rig.out.try_pop(job));
  EXPECT_EQ(job->loop.report.candidates, 1);
  EXPECT_LT(job->loop.report.wordMatches, slam::LoopClosingOptions{}.minWordMatches);
  EXPECT_FALSE(job->loop.verified.has_value());
  EXPECT_FALSE(job->loop.report.closed);
  EXPECT_TRUE(slam::applyLoop(rig.scene.map, job->loop).empty()) << "nothing to merge";
}

TEST(LoopClosingTask, AGlobalBaIsCopiedInOneRunAndAdjustedInTheNext) {
  Rig rig;
  slam::SnapshotPool snapshots(2);
  rt::PoolPtr<LoopJob> job = rig.pool.acquire();
  ASSERT_TRUE(job);
  job->globalBa = true;
  job->map = snapshots.take(rig.scene.map);
  ASSERT_TRUE(rig.in.try_push(std::move(job)));

  rig.run();  // the copy from the snapshot, then the task asks for its next run
  EXPECT_EQ(rig.self.count(), 1u);
  EXPECT_EQ(rig.tracking.count(), 0u);
  EXPECT_FALSE(rig.out.try_pop(job)) << "not done yet";

  rig.run();  // the adjustment: a map this small is done in one slice
  EXPECT_EQ(rig.tracking.count(), 1u);
  EXPECT_EQ(rig.self.count(), 1u);
  ASSERT_TRUE(rig.out.try_pop(job));
  EXPECT_TRUE(job->globalBa);
  EXPECT_FALSE(job->map) << "the snapshot is let go once copied";
  EXPECT_EQ(job->ba.cams.size(), 2u) << "both keyframes";
  EXPECT_GT(job->ba.pts.size(), 100u);
  EXPECT_EQ(job->ba.slices, 1);
  EXPECT_GT(job->ba.report.iterations, 0);
  EXPECT_LE(job->ba.report.finalChi2, job->ba.report.initialChi2);
  EXPECT_FALSE(slam::applyGlobalBa(rig.scene.map, job->ba).empty()) << "merged: not stale";

  rig.run();
  EXPECT_EQ(rig.tracking.count() + rig.self.count(), 2u) << "nothing more to do";
}

}  // namespace
}  // namespace explorb::app
