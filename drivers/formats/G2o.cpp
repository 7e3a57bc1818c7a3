#include "drivers/formats/G2o.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <istream>
#include <ostream>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

// Decisions of the reader (the header has the format):
// - Records other than VERTEX_SE3:QUAT and EDGE_SE3:QUAT (FIX, VERTEX_SE2, PARAMS_*, ...) are
//   errors naming the tag, not skipped: a file of another kind must not read as a smaller graph.
// - '#' starts a comment to the end of the line; blank lines are skipped; fields are separated by
//   any white space (so CRLF files read too).
// - Ids are non-negative integers (g2o keeps -1 for "no vertex"), unique among the vertices.
//   Vertices are indexed in file order; an edge may come before its vertices (resolved at the end,
//   its own line named when a vertex is missing).
// - Numbers are decimal (std::from_chars: independent of the locale) and must be finite.
// - Quaternions must have unit norm within 1e-3 (a truncated or garbled one, not rounding) and
//   are normalised.
// - The edge's measurement is checked like a vertex's pose but not kept: PoseGraph edges carry
//   the information only (their relative pose is that of their vertices).
// - The information is required finite only; the weight is dOptimality() of its symmetric part,
//   which is 0 for an information that is not positive definite.

namespace explorb::formats {
namespace {

constexpr std::string_view kVertexTag = "VERTEX_SE3:QUAT";
constexpr std::string_view kEdgeTag = "EDGE_SE3:QUAT";
constexpr std::string_view kVertexForm = "VERTEX_SE3:QUAT id x y z qx qy qz qw";
constexpr std::string_view kEdgeForm =
    "EDGE_SE3:QUAT from to x y z qx qy qz qw and the 21 upper-triangle information values";
constexpr std::size_t kVertexFields = 1 + 1 + 7;
constexpr std::size_t kEdgeFields = 1 + 2 + 7 + 21;
constexpr double kUnitTolerance = 1e-3;

// g2o index i of the information is the project's index kSwap[i]: (translation, rotation) against
// (rotation, translation). The permutation is its own inverse, so it serves both directions.
constexpr std::array<int, 6> kSwap = {3, 4, 5, 0, 1, 2};

// Shortest decimal text that reads back to the same double (std::to_chars): full precision.
void putNumber(std::ostream& out, double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  assert(ec == std::errc());
  out << ' ' << std::string_view(buf.data(), static_cast<std::size_t>(end - buf.data()));
}

void putPose(std::ostream& out, const SE3& T) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(T.linear()).normalized();
  const Vec3 t = T.translation();
  for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) putNumber(out, v);
}

bool parseNumber(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars takes no plus sign
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

bool parseId(std::string_view s, int& id) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size() && id >= 0;
}

struct PendingEdge {
  int fromId, toId, line;
  Mat6 information;
};

// One record's fields; fail() gives the error text of the record (without source and line).
class Record {
 public:
  explicit Record(std::vector<std::string> fields) : f_(std::move(fields)) {}
  [[nodiscard]] std::size_t size() const { return f_.size(); }
  [[nodiscard]] const std::string& operator[](std::size_t i) const { return f_[i]; }

  // Fields [first, first + n) as finite numbers; false (and error) on the first that is not.
  bool numbers(std::size_t first, std::size_t n, double* out, std::string& error) const {
    for (std::size_t i = 0; i < n; ++i) {
      const std::string& s = f_[first + i];
      if (!parseNumber(s, out[i])) {
        error = "field " + std::to_string(first + i + 1) + " is not a number: '" + s + "' (expected a decimal number)";
        return false;
      }
      if (!std::isfinite(out[i])) {
        error = "field " + std::to_string(first + i + 1) + " is not finite: '" + s + "' (expected a finite number)";
        return false;
      }
    }
    return true;
  }
  bool id(std::size_t i, int& out, std::string& error) const {
    if (parseId(f_[i], out)) return true;
    error = "field " + std::to_string(i + 1) + " is not an id: '" + f_[i] + "' (expected a non-negative integer)";
    return false;
  }
  // x y z qx qy qz qw from field `first` on.
  bool pose(std::size_t first, SE3& T, std::string& error) const {
    double v[7];
    if (!numbers(first, 7, v, error)) return false;
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::fabs(q.norm() - 1) > kUnitTolerance) {
      std::ostringstream os;
      os << "the quaternion has norm " << q.norm() << " (expected qx qy qz qw of unit length, within " << kUnitTolerance
         << ")";
      error = os.str();
      return false;
    }
    T = SE3::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Vec3(v[0], v[1], v[2]);
    return true;
  }

 private:
  std::vector<std::string> f_;
};

std::string fieldCount(const Record& r, std::string_view form) {
  return std::string(r[0]) + " with " + std::to_string(r.size() - 1) + " values (expected " + std::string(form) + ")";
}

}  // namespace

void writeG2o(std::ostream& out, const PoseGraph& g) {
  for (const Vertex& v : g.vertices) {
    out << kVertexTag << ' ' << v.id;
    putPose(out, v.Twc);
    out << '\n';
  }
  for (const Edge& e : g.edges) {
    assert(e.from >= 0 && e.to >= 0 && static_cast<std::size_t>(e.from) < g.vertices.size() &&
           static_cast<std::size_t>(e.to) < g.vertices.size());
    const Vertex& a = g.vertices[static_cast<std::size_t>(e.from)];
    const Vertex& b = g.vertices[static_cast<std::size_t>(e.to)];
    out << kEdgeTag << ' ' << a.id << ' ' << b.id;
    putPose(out, a.Twc.inverse() * b.Twc);
    // The upper triangle of the symmetric part, in g2o's order (a symmetric one is written as is).
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) {
        const int p = kSwap[static_cast<std::size_t>(i)], q = kSwap[static_cast<std::size_t>(j)];
        putNumber(out, 0.5 * (e.information(p, q) + e.information(q, p)));
      }
    }
    out << '\n';
  }
}

std::variant<PoseGraph, std::string> readG2o(std::istream& in, const std::string& source) {
  PoseGraph g;
  std::unordered_map<int, std::pair<int, int>> vertexOf;  // id -> (index, line)
  std::vector<PendingEdge> edges;
  const auto at = [&](int line, const std::string& what) { return source + ":" + std::to_string(line) + ": " + what; };
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream is(line);
    std::vector<std::string> fields;
    for (std::string f; is >> f;) fields.push_back(f);
    if (fields.empty()) continue;
    const Record r(std::move(fields));
    std::string error;
    if (r[0] == kVertexTag) {
      if (r.size() != kVertexFields) return at(n, fieldCount(r, kVertexForm));
      Vertex v;
      if (!r.id(1, v.id, error) || !r.pose(2, v.Twc, error)) return at(n, error);
      const auto [it, fresh] = vertexOf.try_emplace(v.id, static_cast<int>(g.vertices.size()), n);
      if (!fresh) {
        return at(n, "vertex " + std::to_string(v.id) + " is already defined on line " +
                         std::to_string(it->second.second) + " (expected unique vertex ids)");
      }
      g.vertices.push_back(v);
    } else if (r[0] == kEdgeTag) {
      if (r.size() != kEdgeFields) return at(n, fieldCount(r, kEdgeForm));
      PendingEdge e{0, 0, n, Mat6::Zero()};
      SE3 measurement;
      double upper[21];
      if (!r.id(1, e.fromId, error) || !r.id(2, e.toId, error) || !r.pose(3, measurement, error) ||
          !r.numbers(10, 21, upper, error)) {
        return at(n, error);
      }
      if (e.fromId == e.toId) {
        return at(n, "edge from vertex " + std::to_string(e.fromId) + " to itself (expected two different vertices)");
      }
      std::size_t k = 0;
      for (int i = 0; i < 6; ++i) {
        for (int j = i; j < 6; ++j) {
          const int p = kSwap[static_cast<std::size_t>(i)], q = kSwap[static_cast<std::size_t>(j)];
          e.information(p, q) = e.information(q, p) = upper[k++];
        }
      }
      edges.push_back(e);
    } else {
      return at(n, "unsupported record '" + r[0] + "' (expected " + std::string(kVertexTag) + " or " +
                       std::string(kEdgeTag) + ")");
    }
  }
  if (in.bad()) return source + ": read error after line " + std::to_string(n);
  g.edges.reserve(edges.size());
  for (const PendingEdge& p : edges) {
    Edge e;
    for (const auto& [id, index] : {std::pair{p.fromId, &e.from}, std::pair{p.toId, &e.to}}) {
      const auto it = vertexOf.find(id);
      if (it == vertexOf.end()) {
        return at(p.line, "edge to vertex " + std::to_string(id) + ", which is not defined (expected the id of a " +
                              std::string(kVertexTag) + " record of the file)");
      }
      *index = it->second.first;
    }
    e.information = p.information;
    e.weight = dOptimality(e.information);
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace explorb::formats
