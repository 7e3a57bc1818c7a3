// graph_extraction: each run asks for a map snapshot and turns the one that arrived into the
// weighted pose graph, scored (log t(G), D-opt), published on rt/explorb/pose_graph (loopback DDS,
// domain 217) in the map frame and kept for the decision task. The map is a small RGB-D one built
// here (slam::Map, the two-view scene's cameras): three keyframes 20 cm apart sharing 150 points
// with depth, so that every pair is an edge of positive weight; the snapshots are the test's own,
// handed over through the channel as map_snapshot does. Each graph
// is checked against an independent extraction of the same snapshot (graph::extractPoseGraph and
// decision::logSpanningTrees).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <variant>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"
#include "firmware_app/decision/DOptimality.hpp"
#include "firmware_app/graph/Extraction.hpp"
#include "firmware_app/slam/features/ScalePyramid.hpp"
#include "firmware_app/tasks/GraphTask.hpp"
#include "firmware_app/topology/TaskTable.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"
#include "tests/support/TwoViewScene.hpp"

namespace explorb::app {
namespace {

constexpr std::uint32_t kDomain = 217;
const mapping::Pose2 kStart{1.0, 2.0, 0.5};

// Keyframes at `xs` (along x, looking along +z), 150 points 2-4 m ahead seen by all of them, each
// keypoint with its depth (as an RGB-D frame has it) and a random descriptor.
slam::Map depthMap(const slam::RgbdCamera& cam, const std::vector<double>& xs) {
  slam::Map map;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-1, 1), uz(2, 4);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<slam::Vec3> X;
  for (int i = 0; i < 150; ++i) X.push_back(slam::Vec3{ux(rng), ux(rng) * 0.6, uz(rng)});
  for (const double x : xs) {
    slam::Frame f;
    f.width = 640;
    f.height = 480;
    f.Tcw = test::cameraAt(x, 0);
    for (const slam::Vec3& p : X) {
      const slam::Vec3 Xc = f.Tcw * p;
      const slam::Vec3 uvr = cam.project(Xc);
      f.keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F, 0);
      f.depth.push_back(static_cast<float>(Xc.z()));
    }
    f.descriptors.create(static_cast<int>(X.size()), 32, CV_8UC1);
    for (int r = 0; r < f.descriptors.rows; ++r)
      for (int c = 0; c < 32; ++c) f.descriptors.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(byte(rng));
    f.grid.build(f.keypoints, f.width, f.height);
    (void)map.addKeyFrame(f, std::vector<int>(f.size(), -1));
  }
  for (std::size_t i = 0; i < X.size(); ++i) {  // keypoint i of every keyframe is point i
    const int p = map.addPoint(X[i], 0, static_cast<int>(i));
    for (int k = 1; k < map.keyframes(); ++k) map.addObservation(p, k, static_cast<int>(i));
  }
  return map;
}

// What the task should make of a snapshot: the full extraction and its scores, computed here.
struct Expected {
  graph::PoseGraph graph;
  double logTrees{0}, dOptimality{0};
};
Expected expected(const slam::MapSnapshot& s, const slam::RgbdCamera& cam, const std::vector<float>& invSigma2) {
  Expected e;
  e.graph = graph::extractPoseGraph(s, cam, invSigma2);
  std::vector<decision::WeightedEdge> edges;
  for (const graph::Edge& x : e.graph.edges) {
    if (x.weight > 0) edges.push_back({x.from, x.to, x.weight});
  }
  const int n = static_cast<int>(e.graph.vertices.size());
  e.logTrees = decision::logSpanningTrees(n, edges);
  e.dOptimality = std::pow(n * std::exp(e.logTrees), 1.0 / n);  // (|V| t(G))^(1/|V|)
  return e;
}

// A copy of what arrived on rt/explorb/pose_graph (the sample is loaned only inside take()).
struct Message {
  std::string frame;
  rt::Nanos stamp{0};
  std::vector<std::uint32_t> ids;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> orientations;
  std::vector<std::uint32_t> from, to, shared;
  std::vector<double> weights;
  double logTrees{0}, dOptimality{0};
};

struct Rig {
  slam::ScalePyramid pyramid = slam::scalePyramid(slam::OrbOptions{});
  slam::RgbdCamera cam;
  slam::Map map = depthMap(cam, {0.0, 0.2, 0.4});
  slam::SnapshotChannel channel;
  rt::Mailbox<mapping::Pose2> origins;
  GraphTask task;
  explicit Rig(const dds::Participant* p)
      : task(channel, cam, pyramid.invSigma2, telemetry::PoseGraphWriter(p), kStart,
             table::budgetOf("graph_extraction"), &origins) {}
  // map_snapshot's part: the map at its version into the channel.
  slam::SnapshotChannel::Ptr serve() {
    slam::SnapshotChannel::Ptr s = slam::takeSnapshot(map);
    channel.publish(s);
    return s;
  }
  void run(rt::Nanos now) { task.run(rt::TaskContext{now, now}); }
};

void expectCounters(const GraphTask& task, const Expected& e, std::uint64_t graphs) {
  const GraphCounters& c = task.counters();
  EXPECT_EQ(c.graphs.load(), graphs);
  EXPECT_EQ(c.vertices.load(), e.graph.vertices.size());
  EXPECT_EQ(c.edges.load(), e.graph.edges.size());
  EXPECT_NEAR(c.logTrees.load(), e.logTrees, 1e-9 * std::abs(e.logTrees));
  EXPECT_NEAR(c.dOptimality.load(), e.dOptimality, 1e-9 * e.dOptimality);
}

void expectGraph(const ScoredGraph& g, const Expected& e, std::uint64_t version) {
  EXPECT_EQ(g.mapVersion, version);
  ASSERT_EQ(g.graph.vertices.size(), e.graph.vertices.size());
  for (std::size_t i = 0; i < g.graph.vertices.size(); ++i) {
    EXPECT_EQ(g.graph.vertices[i].id, e.graph.vertices[i].id);
    EXPECT_LT((g.graph.vertices[i].Twc.matrix() - e.graph.vertices[i].Twc.matrix()).norm(), 1e-12);
  }
  ASSERT_EQ(g.graph.edges.size(), e.graph.edges.size());
  for (std::size_t i = 0; i < g.graph.edges.size(); ++i) {
    EXPECT_EQ(g.graph.edges[i].from, e.graph.edges[i].from);
    EXPECT_EQ(g.graph.edges[i].to, e.graph.edges[i].to);
    EXPECT_EQ(g.graph.edges[i].sharedObservations, e.graph.edges[i].sharedObservations);
    EXPECT_NEAR(g.graph.edges[i].weight, e.graph.edges[i].weight, 1e-9 * e.graph.edges[i].weight);
  }
  EXPECT_NEAR(g.logTrees, e.logTrees, 1e-9 * std::abs(e.logTrees));
  EXPECT_NEAR(g.dOptimality, e.dOptimality, 1e-9 * e.dOptimality);
}

TEST(GraphTask, SlicesARebuildByTheTablesBudget) {
  Rig rig(nullptr);
  // 500 points a millisecond, for 40 % of graph_extraction's 100 ms.
  EXPECT_EQ(rig.task.rebuildSlicePoints(), 20000);
  EXPECT_EQ(rig.task.invSigma2(), rig.pyramid.invSigma2);
}

TEST(GraphTask, NoSnapshotNoGraphButTheNextIsAskedFor) {
  Rig rig(nullptr);
  EXPECT_FALSE(rig.channel.wanted());
  rig.run(0);
  EXPECT_TRUE(rig.channel.wanted()) << "asked for the next run";
  EXPECT_EQ(rig.task.counters().graphs.load(), 0u);
  EXPECT_EQ(rig.task.counters().published.load(), 0u);
  std::shared_ptr<const ScoredGraph> g;
  EXPECT_FALSE(rig.task.latest(g));
}

TEST(GraphTask, WithoutDdsTheGraphIsExtractedScoredAndKeptButNotPublished) {
  Rig rig(nullptr);
  const slam::SnapshotChannel::Ptr s = rig.serve();
  rig.run(rt::fromSeconds(1));
  const Expected e = expected(*s, rig.cam, rig.pyramid.invSigma2);
  ASSERT_EQ(e.graph.vertices.size(), 3u);
  ASSERT_EQ(e.graph.edges.size(), 3u) << "every pair shares the 150 points";
  ASSERT_TRUE(std::isfinite(e.logTrees)) << "connected, every weight positive";
  expectCounters(rig.task, e, 1);
  EXPECT_EQ(rig.task.counters().published.load(), 0u) << "no writer";
  std::shared_ptr<const ScoredGraph> g;
  ASSERT_TRUE(rig.task.latest(g));
  expectGraph(*g, e, s->version);
}

TEST(GraphTask, ExtractsScoresAndPublishesEachNewSnapshotOnceInTheMapFrame) {
  auto participant = tasktest::loopback(kDomain);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  const dds::Participant& p = std::get<dds::Participant>(participant);
  auto created = dds::Reader<dds::PoseGraph>::create(p, "rt/explorb/pose_graph", dds::qosOf("rt/explorb/pose_graph"));
  ASSERT_TRUE(std::holds_alternative<dds::Reader<dds::PoseGraph>>(created));
  dds::Reader<dds::PoseGraph>& reader = std::get<dds::Reader<dds::PoseGraph>>(created);
  std::vector<Message> received;
  auto receive = [&] {
    (void)reader.take([&](const dds::PoseGraph& m, const dds_sample_info_t&) {
      Message r;
      r.frame = m.header.frame_id;
      r.stamp = rt::Nanos{m.header.stamp.sec} * rt::kNanosPerSecond + m.header.stamp.nanosec;
      for (std::uint32_t i = 0; i < m.vertices._length; ++i) {
        const auto& v = m.vertices._buffer[i];
        r.ids.push_back(v.id);
        r.positions.emplace_back(v.pose.position.x, v.pose.position.y, v.pose.position.z);
        r.orientations.emplace_back(v.pose.orientation.w, v.pose.orientation.x, v.pose.orientation.y,
                                    v.pose.orientation.z);
      }
      for (std::uint32_t i = 0; i < m.edges._length; ++i) {
        const auto& x = m.edges._buffer[i];
        r.from.push_back(x.from_id);
        r.to.push_back(x.to_id);
        r.weights.push_back(x.weight);
        r.shared.push_back(x.shared_observations);
      }
      r.logTrees = m.log_spanning_trees;
      r.dOptimality = m.d_optimality;
      received.push_back(std::move(r));
    });
  };
  // The message against the expected graph, its vertices placed in the map for the base at `origin`.
  auto expectMessage = [&](const Message& m, const Expected& e, const mapping::Pose2& origin, rt::Nanos stamp) {
    EXPECT_EQ(m.frame, "map");
    EXPECT_EQ(m.stamp, stamp);
    const slam::SE3 Tms = mapFromSlam(CameraMount{}, origin);
    ASSERT_EQ(m.ids.size(), e.graph.vertices.size());
    for (std::size_t i = 0; i < m.ids.size(); ++i) {
      EXPECT_EQ(m.ids[i], static_cast<std::uint32_t>(e.graph.vertices[i].id)) << "keyframe ids";
      const slam::SE3 Tmc = Tms * e.graph.vertices[i].Twc;
      EXPECT_LT((m.positions[i] - Tmc.translation()).norm(), 1e-9) << "vertex " << i;
      EXPECT_LT(m.orientations[i].angularDistance(Eigen::Quaterniond(Tmc.linear())), 1e-9) << "vertex " << i;
    }
    ASSERT_EQ(m.from.size(), e.graph.edges.size());
    for (std::size_t i = 0; i < m.from.size(); ++i) {
      const graph::Edge& x = e.graph.edges[i];
      EXPECT_EQ(m.from[i], static_cast<std::uint32_t>(e.graph.vertices[static_cast<std::size_t>(x.from)].id));
      EXPECT_EQ(m.to[i], static_cast<std::uint32_t>(e.graph.vertices[static_cast<std::size_t>(x.to)].id));
      EXPECT_EQ(m.shared[i], static_cast<std::uint32_t>(x.sharedObservations));
      EXPECT_NEAR(m.weights[i], x.weight, 1e-9 * x.weight);
    }
    EXPECT_NEAR(m.logTrees, e.logTrees, 1e-9 * std::abs(e.logTrees));
    EXPECT_NEAR(m.dOptimality, e.dOptimality, 1e-9 * e.dOptimality);
  };

  Rig rig(&p);
  std::shared_ptr<const ScoredGraph> g;

  // The first snapshot: one graph, published with the start pose as the SLAM's origin.
  const slam::SnapshotChannel::Ptr first = rig.serve();
  rig.run(rt::fromSeconds(1));
  const Expected e1 = expected(*first, rig.cam, rig.pyramid.invSigma2);
  ASSERT_EQ(e1.graph.vertices.size(), 3u);
  ASSERT_EQ(e1.graph.edges.size(), 3u);
  ASSERT_TRUE(std::isfinite(e1.logTrees));
  expectCounters(rig.task, e1, 1);
  EXPECT_EQ(rig.task.counters().published.load(), 1u);
  ASSERT_TRUE(rig.task.latest(g));
  expectGraph(*g, e1, first->version);
  EXPECT_FALSE(rig.task.latest(g)) << "handed out once";
  ASSERT_TRUE(tasktest::pollUntil([&] {
    receive();
    return !received.empty();
  }));
  ASSERT_EQ(received.size(), 1u);
  expectMessage(received[0], e1, kStart, rt::fromSeconds(1));

  // The same version again (a copy of the unchanged map): not processed a second time.
  rig.run(rt::fromSeconds(2));  // nothing served
  (void)rig.serve();
  rig.run(rt::fromSeconds(3));
  EXPECT_EQ(rig.task.counters().graphs.load(), 1u);
  EXPECT_EQ(rig.task.counters().published.load(), 1u);
  EXPECT_FALSE(rig.task.latest(g));

  // The map changed (keyframe 1 no longer sees one of the points) and navigation published the
  // SLAM's origin: the new graph, its vertices placed from that origin.
  int point = -1;
  for (int i = 0; i < rig.map.points() && point < 0; ++i) {
    const slam::MapPoint& mp = rig.map.point(i);
    if (!mp.bad && mp.observations.size() == 3) point = i;
  }
  ASSERT_GE(point, 0);
  rig.map.eraseObservation(point, 1);
  const mapping::Pose2 origin{-3.0, 0.5, -1.0};
  rig.origins.publish(origin);
  const slam::SnapshotChannel::Ptr second = rig.serve();
  ASSERT_NE(second->version, first->version);
  rig.run(rt::fromSeconds(4));
  const Expected e2 = expected(*second, rig.cam, rig.pyramid.invSigma2);
  ASSERT_EQ(e2.graph.edges.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {  // the pairs with keyframe 1 share one point fewer
    const graph::Edge& x = e2.graph.edges[i];
    const int fewer = x.from == 1 || x.to == 1 ? 1 : 0;
    EXPECT_EQ(x.sharedObservations, e1.graph.edges[i].sharedObservations - fewer) << x.from << "-" << x.to;
  }
  expectCounters(rig.task, e2, 2);
  EXPECT_EQ(rig.task.counters().published.load(), 2u);
  ASSERT_TRUE(rig.task.latest(g));
  expectGraph(*g, e2, second->version);
  ASSERT_TRUE(tasktest::pollUntil([&] {
    receive();
    return received.size() >= 2;
  }));
  ASSERT_EQ(received.size(), 2u);
  expectMessage(received[1], e2, origin, rt::fromSeconds(4));
  EXPECT_TRUE(rig.channel.wanted()) << "the next asked for";
}

}  // namespace
}  // namespace explorb::app
