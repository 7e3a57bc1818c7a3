#include "firmware_app/graph/IncrementalExtraction.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::graph {

namespace {

int livePoints(const slam::MapSnapshot& map) {
  int live = 0;
  for (const slam::MapSnapshot::PointView& p : map.points) live += p.count == 0 ? 0 : 1;
  return live;
}

}  // namespace

PoseGraph IncrementalExtractor::extract(std::shared_ptr<const slam::MapSnapshot> map) {
  edgesRecomputed_ = 0;
  pointsRecomputed_ = 0;
  lastFull_ = false;
  fresh_ = true;
  if (!map || !ordered(*map)) {  // the caches need vertex order = id order: the reference instead
    reset();
    lastFull_ = true;
    if (!map) return {};
    pointsRecomputed_ = livePoints(*map);
    PoseGraph g = extractPoseGraph(*map, cam_, invSigma2_, o_.extraction);
    edgesRecomputed_ = static_cast<int>(g.edges.size());
    return g;
  }
  indexKeyframes(*map, vertexNow_);
  if (!rebuilding() && (!previous_ || sinceFull_ >= o_.fullRebuildEvery)) startBuild(map);
  if (rebuilding()) continueBuild();
  if (previous_ && !catchUp(*map)) {  // most points changed: the table is of no use, rebuild it
    previous_.reset();
    startBuild(map);
    continueBuild();  // unsliced, the table is of `map` now: nothing to catch up
  }
  if (!previous_) {
    fresh_ = false;
    return {};
  }
  PoseGraph g = edges(*map);
  previous_ = std::move(map);
  std::swap(vertexBefore_, vertexNow_);
  return g;
}

void IncrementalExtractor::reset() {
  previous_.reset();
  buildTarget_.reset();
  vertexBefore_.clear();
  sinceFull_ = 0;
}

void IncrementalExtractor::startBuild(std::shared_ptr<const slam::MapSnapshot> map) {
  buildTarget_ = std::move(map);
  buildVertex_ = vertexNow_;
  buildNext_ = 0;
  for (std::vector<Pair>& row : buildPairs_) row.clear();  // keeps the rows' storage
}

// Adds the next slice of the rebuild's live points; once they are all in, its table replaces pairs_
// and its snapshot becomes the reference (every edge stale: redone by edges()).
void IncrementalExtractor::continueBuild() {
  const std::vector<slam::MapSnapshot::PointView>& points = buildTarget_->points;
  for (int added = 0; buildNext_ < points.size() && (o_.rebuildSlicePoints <= 0 || added < o_.rebuildSlicePoints);
       ++buildNext_) {
    const slam::MapSnapshot::PointView& p = points[buildNext_];
    if (p.count == 0) continue;
    ++added;
    ++pointsRecomputed_;
    addTerm(*buildTarget_, buildVertex_, p, true, buildPairs_);
  }
  if (buildNext_ < points.size()) return;
  pairs_.swap(buildPairs_);
  previous_ = std::move(buildTarget_);
  vertexBefore_ = buildVertex_;
  sinceFull_ = 0;
  lastFull_ = true;
}

// Brings pairs_ from previous_ to `map`: the changed points' old terms out (against the previous
// snapshot's keyframes), their new ones in. False, and nothing done, when more than
// fullRebuildFraction of the live points changed.
bool IncrementalExtractor::catchUp(const slam::MapSnapshot& map) {
  markChangedKeyframes(*previous_, map);
  const std::vector<slam::MapSnapshot::PointView>& before = previous_->points;
  const std::vector<slam::MapSnapshot::PointView>& now = map.points;
  changedPoints_.clear();
  int live = 0;
  for (std::size_t p = 0; p < std::max(before.size(), now.size()); ++p) {
    const slam::MapSnapshot::PointView* b = p < before.size() ? &before[p] : nullptr;
    const slam::MapSnapshot::PointView* n = p < now.size() ? &now[p] : nullptr;
    live += n != nullptr && n->count != 0 ? 1 : 0;
    if (pointChanged(*previous_, b, map, n)) changedPoints_.push_back(p);
  }
  if (static_cast<double>(changedPoints_.size()) > o_.fullRebuildFraction * live) return false;
  for (const std::size_t p : changedPoints_) {
    if (p < before.size()) addTerm(*previous_, vertexBefore_, before[p], false, pairs_);
  }
  for (const std::size_t p : changedPoints_) {
    if (p < now.size()) addTerm(map, vertexNow_, now[p], true, pairs_);
  }
  pointsRecomputed_ += static_cast<int>(changedPoints_.size());
  ++sinceFull_;
  return true;
}

const Mat6* IncrementalExtractor::block(int a, int b, int* shared) const {
  if (a > b) std::swap(a, b);
  if (a < 0 || static_cast<std::size_t>(a) >= pairs_.size()) return nullptr;
  const std::vector<Pair>& row = pairs_[static_cast<std::size_t>(a)];
  const auto it = std::lower_bound(row.begin(), row.end(), b, [](const Pair& q, int id) { return q.b < id; });
  if (it == row.end() || it->b != b) return nullptr;
  if (shared != nullptr) *shared = it->shared;
  return &it->block;
}

bool IncrementalExtractor::ordered(const slam::MapSnapshot& map) {
  int last = -1;
  for (const slam::MapSnapshot::KeyFrameView& k : map.keyframes) {
    if (k.id <= last) return false;
    last = k.id;
  }
  return true;
}

void IncrementalExtractor::indexKeyframes(const slam::MapSnapshot& map, std::vector<int>& vertexById) {
  vertexById.assign(map.keyframes.empty() ? 0 : static_cast<std::size_t>(map.keyframes.back().id) + 1, -1);
  for (std::size_t v = 0; v < map.keyframes.size(); ++v) {
    vertexById[static_cast<std::size_t>(map.keyframes[v].id)] = static_cast<int>(v);
  }
}

void IncrementalExtractor::markChangedKeyframes(const slam::MapSnapshot& before, const slam::MapSnapshot& now) {
  keyframeChanged_.assign(std::max(vertexBefore_.size(), vertexNow_.size()), 0);
  for (std::size_t id = 0; id < keyframeChanged_.size(); ++id) {
    const int b = id < vertexBefore_.size() ? vertexBefore_[id] : -1, n = id < vertexNow_.size() ? vertexNow_[id] : -1;
    if (b < 0 && n < 0) continue;
    if (b < 0 || n < 0) {  // new or culled
      keyframeChanged_[id] = 1;
      continue;
    }
    const slam::MapSnapshot::KeyFrameView& kb = before.keyframes[static_cast<std::size_t>(b)];
    const slam::MapSnapshot::KeyFrameView& kn = now.keyframes[static_cast<std::size_t>(n)];
    keyframeChanged_[id] = kb.Tcw.matrix() != kn.Tcw.matrix() || kb.features != kn.features ? 1 : 0;
  }
}

bool IncrementalExtractor::changed(int id) const noexcept {
  return id >= 0 && static_cast<std::size_t>(id) < keyframeChanged_.size() &&
         keyframeChanged_[static_cast<std::size_t>(id)] != 0;
}

bool IncrementalExtractor::pointChanged(const slam::MapSnapshot& mapBefore, const slam::MapSnapshot::PointView* before,
                                        const slam::MapSnapshot& mapNow,
                                        const slam::MapSnapshot::PointView* now) const {
  const bool was = before != nullptr && before->count != 0, is = now != nullptr && now->count != 0;
  if (!was && !is) return false;
  if (was != is || before->Xw != now->Xw ||
      !std::ranges::equal(mapBefore.observationsOf(*before), mapNow.observationsOf(*now)))
    return true;
  // Same position, same observations: the term changes only with an observer's pose (or its existence).
  return std::ranges::any_of(mapNow.observationsOf(*now), [this](const auto& o) { return changed(o.first); });
}

// Point p's term, exactly as reducedCameraHessian computes it (same order of operations, so that a
// full rebuild gives the reference's blocks bit for bit): Hpp and each observer's H_cp from the
// reprojection Jacobians, the point marginalised if Hpp is positive definite.
void IncrementalExtractor::addTerm(const slam::MapSnapshot& map, const std::vector<int>& vertexById,
                                   const slam::MapSnapshot::PointView& p, bool add, PairTable& table) {
  if (p.count < 2) return;
  observers_.clear();
  slam::Mat3 Hpp = slam::Mat3::Zero();
  for (const auto& [kf, kp] : map.observationsOf(p)) {
    const int v =
        kf >= 0 && static_cast<std::size_t>(kf) < vertexById.size() ? vertexById[static_cast<std::size_t>(kf)] : -1;
    if (v < 0) continue;
    const slam::MapSnapshot::KeyFrameView& k = map.keyframes[static_cast<std::size_t>(v)];
    const slam::Observation obs = k.features->observation(static_cast<std::size_t>(kp), cam_, invSigma2_);
    const slam::ReprojectionTerms t = slam::reprojection(cam_, k.Tcw, p.Xw, obs);
    if (!t.inFront) continue;
    const double w = obs.information;
    Hpp += w * t.dPoint.transpose() * t.dPoint;
    observers_.push_back({kf, w * t.dPose.transpose() * t.dPoint, Eigen::Matrix<double, 3, 6>::Zero()});
  }
  if (observers_.size() < 2) return;
  const Eigen::LDLT<slam::Mat3> ldlt(Hpp);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) return;  // a point depth cannot fix
  for (Observer& s : observers_) s.HppInvHpc = ldlt.solve(s.Hcp.transpose());
  for (const Observer& a : observers_) {
    for (const Observer& b : observers_) {
      if (b.id > a.id) accumulate(a, b, add, table);
    }
  }
}

// Block (a, b) += or -= the point's -H_ap Hpp^-1 H_pb; a pair no point shares any more is dropped
// (its block is zero up to rounding).
void IncrementalExtractor::accumulate(const Observer& a, const Observer& b, bool add, PairTable& table) {
  if (static_cast<std::size_t>(a.id) >= table.size()) table.resize(static_cast<std::size_t>(a.id) + 1);
  std::vector<Pair>& row = table[static_cast<std::size_t>(a.id)];
  auto it = std::lower_bound(row.begin(), row.end(), b.id, [](const Pair& q, int id) { return q.b < id; });
  if (it == row.end() || it->b != b.id) {
    it = row.insert(it, Pair{});
    it->b = b.id;
  }
  if (add) {
    it->block.noalias() -= a.Hcp * b.HppInvHpc;
    ++it->shared;
  } else {
    it->block.noalias() += a.Hcp * b.HppInvHpc;
    --it->shared;
  }
  it->stale = true;
  if (it->shared <= 0) row.erase(it);
}

// The graph from the pair table: vertices in the snapshot's order, edges by (from, to) as
// extractPoseGraph lists them (vertex order is id order); an edge's information is redone only if
// its block or one of its poses changed.
PoseGraph IncrementalExtractor::edges(const slam::MapSnapshot& map) {
  PoseGraph g;
  g.vertices.reserve(map.keyframes.size());
  for (const slam::MapSnapshot::KeyFrameView& k : map.keyframes) g.vertices.push_back({k.id, k.Tcw.inverse(), false});
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
    const slam::MapSnapshot::KeyFrameView& ki = map.keyframes[i];
    if (static_cast<std::size_t>(ki.id) >= pairs_.size()) continue;
    for (Pair& q : pairs_[static_cast<std::size_t>(ki.id)]) {
      if (q.shared < o_.extraction.minShared) continue;
      // Both ends are in this snapshot: a pair lives only while one of its points sees both.
      const int j = vertexNow_[static_cast<std::size_t>(q.b)];
      if (q.stale || changed(ki.id) || changed(q.b)) {
        q.information = edgeInformation(q.block, ki.Tcw, map.keyframes[static_cast<std::size_t>(j)].Tcw);
        q.weight = dOptimality(q.information);
        q.stale = false;
        ++edgesRecomputed_;
      }
      Edge e;
      e.from = static_cast<int>(i);
      e.to = j;
      e.kind = EdgeKind::Covisibility;
      e.information = q.information;
      e.weight = q.weight;
      e.sharedObservations = q.shared;
      g.edges.push_back(e);
    }
  }
  return g;
}

}  // namespace explorb::graph
