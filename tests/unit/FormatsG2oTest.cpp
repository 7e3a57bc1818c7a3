// g2o's SE3:QUAT text: a graph round-trips with its ids, poses and informations, weights are the
// informations' D-optimality; the information blocks are swapped to g2o's (translation, rotation)
// order on the way out and back; the measurement written is T_from^-1 T_to; comments, blank lines,
// CRLF and edges before their vertices read; every malformed record is refused naming its line.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/formats/G2o.hpp"

namespace explorb::formats {
namespace {

// 21 values: the upper triangle of a unit information.
const std::string kUnitUpper = "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
const std::string kIdentity = "0 0 0 0 0 0 1";

std::variant<PoseGraph, std::string> read(const std::string& text) {
  std::istringstream in(text);
  return readG2o(in, "test.g2o");
}

std::vector<std::string> fieldsOf(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> out;
  for (std::string f; is >> f;) out.push_back(f);
  return out;
}

SE3 randomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  SE3 T = SE3::Identity();
  T.linear() = Eigen::Quaterniond{n(rng), n(rng), n(rng), n(rng)}.normalized().toRotationMatrix();
  T.translation() = Vec3{n(rng), n(rng), n(rng)} * 3.0;
  return T;
}

Mat6 randomInformation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Mat6 A;
  for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = u(rng);
  return A * A.transpose() * 250.0 + Mat6::Identity() * 1e-3;  // couples rotation and translation
}

TEST(G2o, RoundTripKeepsIdsPosesAndInformations) {
  std::mt19937 rng(8);
  PoseGraph g;
  for (const int id : {10, 3, 7, 42, 0}) g.vertices.push_back({id, randomPose(rng), false});
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 0}, {1, 3}}) {
    Edge e;
    e.from = a;
    e.to = b;
    e.kind = EdgeKind::Odometry;
    e.information = randomInformation(rng);
    e.weight = dOptimality(e.information);
    g.edges.push_back(e);
  }
  std::ostringstream out;
  writeG2o(out, g);
  const auto back = read(out.str());
  ASSERT_TRUE(std::holds_alternative<PoseGraph>(back)) << std::get<std::string>(back);
  const PoseGraph& r = std::get<PoseGraph>(back);
  ASSERT_EQ(r.vertices.size(), g.vertices.size());
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    EXPECT_EQ(r.vertices[i].id, g.vertices[i].id);
    EXPECT_LT((r.vertices[i].Twc.matrix() - g.vertices[i].Twc.matrix()).cwiseAbs().maxCoeff(), 1e-12) << "vertex " << i;
  }
  ASSERT_EQ(r.edges.size(), g.edges.size());
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const Edge& e = r.edges[i];
    EXPECT_EQ(e.from, g.edges[i].from);
    EXPECT_EQ(e.to, g.edges[i].to);
    EXPECT_EQ(e.kind, EdgeKind::Covisibility) << "kinds are not in the format";
    EXPECT_LE((e.information - g.edges[i].information).norm(), 1e-9 * g.edges[i].information.norm()) << "edge " << i;
    EXPECT_EQ(e.weight, dOptimality(e.information));
    EXPECT_NEAR(e.weight, g.edges[i].weight, 1e-9 * g.edges[i].weight);
    EXPECT_GT(e.weight, 0);
  }
}

TEST(G2o, InformationIsTranslationFirstInTheFile) {
  // g2o's order: translation block diag(1, 2, 3), rotation block diag(4, 5, 6), and the coupling
  // (x, roll) = 0.5 at g2o's (0, 3).
  const std::string upper = "1 0 0 0.5 0 0  2 0 0 0 0  3 0 0 0  4 0 0  5 0  6";
  const auto g = read("VERTEX_SE3:QUAT 1 " + kIdentity + "\nVERTEX_SE3:QUAT 2 " + kIdentity + "\nEDGE_SE3:QUAT 1 2 " +
                      kIdentity + " " + upper + "\n");
  ASSERT_TRUE(std::holds_alternative<PoseGraph>(g)) << std::get<std::string>(g);
  const Mat6& I = std::get<PoseGraph>(g).edges.at(0).information;
  Mat6 expected = Mat6::Zero();  // ours: (omega, v)
  expected.diagonal() << 4, 5, 6, 1, 2, 3;
  expected(0, 3) = expected(3, 0) = 0.5;
  EXPECT_EQ(I, expected);

  // And on the way out: ours rotation block 7, 8, 9, translation 1, 2, 3 -> the file's 1 2 3 first.
  PoseGraph h = std::get<PoseGraph>(g);
  h.edges[0].information = Mat6::Zero();
  h.edges[0].information.diagonal() << 7, 8, 9, 1, 2, 3;
  std::ostringstream out;
  writeG2o(out, h);
  std::istringstream lines(out.str());
  std::string line;
  while (std::getline(lines, line) && line.rfind("EDGE_SE3:QUAT", 0) != 0) {
  }
  const std::vector<std::string> f = fieldsOf(line);
  ASSERT_EQ(f.size(), 31u) << line;
  const std::vector<std::string> info(f.begin() + 10, f.end());
  EXPECT_EQ(info, fieldsOf("1 0 0 0 0 0 2 0 0 0 0 3 0 0 0 7 0 0 8 0 9")) << line;
}

TEST(G2o, EdgesCarryTheRelativePoseAndTheVertexIds) {
  PoseGraph g;
  SE3 a = SE3::Identity(), b = SE3::Identity();
  a.translation() = Vec3(1, 0, 0);
  b.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  b.translation() = Vec3(1, 2, 0);
  g.vertices = {{5, a, false}, {9, b, false}};
  Edge e;
  e.from = 0;
  e.to = 1;
  e.information = Mat6::Identity();
  g.edges = {e};
  std::ostringstream out;
  writeG2o(out, g);
  std::istringstream lines(out.str());
  std::vector<std::vector<std::string>> records;
  for (std::string line; std::getline(lines, line);) records.push_back(fieldsOf(line));
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0][0], "VERTEX_SE3:QUAT");
  EXPECT_EQ(records[0][1], "5");
  const std::vector<std::string>& edge = records[2];
  ASSERT_EQ(edge.size(), 31u);
  EXPECT_EQ(edge[1], "5");
  EXPECT_EQ(edge[2], "9");
  // T_a^-1 T_b: 2 m along a's y, turned by 90 degrees about z.
  const Vec3 t(std::stod(edge[3]), std::stod(edge[4]), std::stod(edge[5]));
  const Eigen::Quaterniond q(std::stod(edge[9]), std::stod(edge[6]), std::stod(edge[7]), std::stod(edge[8]));
  EXPECT_LT((t - Vec3(0, 2, 0)).norm(), 1e-15);
  EXPECT_LT(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))), 1e-15);
}

TEST(G2o, CommentsBlankLinesCrlfAndForwardReferencesRead) {
  const std::string text = "# a pose graph\r\n\r\nEDGE_SE3:QUAT 4 2 " + kIdentity + " " + kUnitUpper +
                           "  # before its vertices\r\n" +
                           "VERTEX_SE3:QUAT 2 1 2 3 0 0 0 1.0005\r\n   \t\nVERTEX_SE3:QUAT 4 " + kIdentity + "\r\n";
  const auto g = read(text);
  ASSERT_TRUE(std::holds_alternative<PoseGraph>(g)) << std::get<std::string>(g);
  const PoseGraph& p = std::get<PoseGraph>(g);
  ASSERT_EQ(p.vertices.size(), 2u);
  ASSERT_EQ(p.edges.size(), 1u);
  EXPECT_EQ(p.edges[0].from, 1) << "id 4 is the second vertex";
  EXPECT_EQ(p.edges[0].to, 0);
  EXPECT_DOUBLE_EQ(p.edges[0].weight, 1.0);
  EXPECT_EQ(p.vertices[0].Twc.translation(), Vec3(1, 2, 3));
  EXPECT_TRUE(p.vertices[0].Twc.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15)) << "normalised";
  const auto empty = read("# nothing\n\n");
  ASSERT_TRUE(std::holds_alternative<PoseGraph>(empty));
  EXPECT_TRUE(std::get<PoseGraph>(empty).vertices.empty());
}

TEST(G2o, MalformedRecordsAreNamedWithTheirLine) {
  const std::string v1 = "VERTEX_SE3:QUAT 1 " + kIdentity + "\n";
  const std::string v2 = "# the second vertex\nVERTEX_SE3:QUAT 2 " + kIdentity + "\n";  // lines 2 and 3
  const std::string edge = "EDGE_SE3:QUAT 1 2 " + kIdentity + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {v1 + v2 + "FIX 1\n", "test.g2o:4: unsupported record 'FIX' (expected VERTEX_SE3:QUAT or EDGE_SE3:QUAT)"},
      {v1 + "VERTEX_SE2 2 0 0 0\n",
       "test.g2o:2: unsupported record 'VERTEX_SE2' (expected VERTEX_SE3:QUAT or EDGE_SE3:QUAT)"},
      {v1 + "VERTEX_SE3:QUAT 2 0 0 0 0 0 0\n",
       "test.g2o:2: VERTEX_SE3:QUAT with 7 values (expected VERTEX_SE3:QUAT id x y z qx qy qz qw)"},
      {v1 + v2 + edge + "1 0 0\n",
       "test.g2o:4: EDGE_SE3:QUAT with 12 values (expected EDGE_SE3:QUAT from to x y z qx qy qz qw and the 21"},
      {v1 + v2 + edge + kUnitUpper + " 1\n", "test.g2o:4: EDGE_SE3:QUAT with 31 values"},
      {v1 + "VERTEX_SE3:QUAT 2 0 zero 0 0 0 0 1\n",
       "test.g2o:2: field 4 is not a number: 'zero' (expected a decimal number)"},
      {v1 + "VERTEX_SE3:QUAT 2 0 1.5.0 0 0 0 0 1\n", "test.g2o:2: field 4 is not a number: '1.5.0'"},
      {v1 + "VERTEX_SE3:QUAT 2 0 0 nan 0 0 0 1\n",
       "test.g2o:2: field 5 is not finite: 'nan' (expected a finite number)"},
      {v1 + v2 + edge + "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 inf\n", "test.g2o:4: field 31 is not finite: 'inf'"},
      {v1 + v2 + edge + "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 x\n", "test.g2o:4: field 31 is not a number: 'x'"},
      {v1 + "VERTEX_SE3:QUAT two " + kIdentity + "\n",
       "test.g2o:2: field 2 is not an id: 'two' (expected a non-negative integer)"},
      {v1 + "VERTEX_SE3:QUAT -3 " + kIdentity + "\n", "test.g2o:2: field 2 is not an id: '-3'"},
      {v1 + "VERTEX_SE3:QUAT 2.5 " + kIdentity + "\n", "test.g2o:2: field 2 is not an id: '2.5'"},
      {v1 + "VERTEX_SE3:QUAT 2 0 0 0 0 0 0 0.5\n",
       "test.g2o:2: the quaternion has norm 0.5 (expected qx qy qz qw of unit length, within 0.001)"},
      {v1 + v2 + "EDGE_SE3:QUAT 1 2 0 0 0 0 0 0 1.01 " + kUnitUpper + "\n", "test.g2o:4: the quaternion has norm 1.01"},
      {v1 + v2 + "VERTEX_SE3:QUAT 1 " + kIdentity + "\n",
       "test.g2o:4: vertex 1 is already defined on line 1 (expected unique vertex ids)"},
      {v1 + "EDGE_SE3:QUAT 1 7 " + kIdentity + " " + kUnitUpper + "\n" + v2,
       "test.g2o:2: edge to vertex 7, which is not defined (expected the id of a VERTEX_SE3:QUAT record of the file)"},
      {v1 + v2 + "EDGE_SE3:QUAT 2 2 " + kIdentity + " " + kUnitUpper + "\n",
       "test.g2o:4: edge from vertex 2 to itself (expected two different vertices)"},
  };
  for (const auto& [text, message] : cases) {
    const auto g = read(text);
    ASSERT_TRUE(std::holds_alternative<std::string>(g)) << "accepted:\n" << text;
    EXPECT_EQ(std::get<std::string>(g).rfind(message, 0), 0u) << std::get<std::string>(g) << "\nexpected: " << message;
  }
}

TEST(G2o, AnInformationThatIsNotPositiveDefiniteWeighsNothing) {
  const auto g = read("VERTEX_SE3:QUAT 1 " + kIdentity + "\nVERTEX_SE3:QUAT 2 " + kIdentity + "\nEDGE_SE3:QUAT 1 2 " +
                      kIdentity + " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 0 0 0 1 0 1\n");
  ASSERT_TRUE(std::holds_alternative<PoseGraph>(g)) << std::get<std::string>(g);
  EXPECT_EQ(std::get<PoseGraph>(g).edges.at(0).weight, 0.0);
}

}  // namespace
}  // namespace explorb::formats
