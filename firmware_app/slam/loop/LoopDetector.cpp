#include "firmware_app/slam/loop/LoopDetector.hpp"

#include <algorithm>

namespace explorb::slam {
namespace {

// Steps 2 and 3: the best member of every group that scores well enough, best first. `found` comes
// from a query with commonShare o.commonWords: the share of common words is filtered there.
std::vector<int> bestOfGroups(const Map& map, std::vector<KeyFrameDatabase::Candidate>& found, double minScore,
                              const LoopDetectorOptions& o) {
  std::erase_if(found, [&](const auto& c) { return c.score < minScore; });
  std::vector<std::pair<double, int>> groups;  // (accumulated score, best member)
  double best = 0;
  for (const auto& c : found) {
    double acc = c.score, bestScore = c.score;
    int bestKf = c.keyframe;
    for (int n : map.covisible(c.keyframe, o.groupSize)) {
      const auto it = std::find_if(found.begin(), found.end(), [&](const auto& f) { return f.keyframe == n; });
      if (it == found.end()) continue;
      acc += it->score;
      if (it->score > bestScore) {
        bestScore = it->score;
        bestKf = n;
      }
    }
    groups.emplace_back(acc, bestKf);
    best = std::max(best, acc);
  }
  std::sort(groups.begin(), groups.end(), std::greater<>());
  std::vector<int> out;
  for (const auto& [acc, kf] : groups) {
    if (acc >= o.groupScore * best && std::find(out.begin(), out.end(), kf) == out.end()) out.push_back(kf);
  }
  return out;
}

}  // namespace

LoopDetection LoopDetector::detect(const Map& map, const KeyFrameDatabase& db, int kf) {
  LoopDetection out;
  const KeyFrame& k = map.keyframe(kf);
  if (kf < lastLoop_ + o_.keyframesAfterLoop || k.bow.words.empty()) return out;
  out.checked = true;
  double minScore = 1;
  for (const auto& [other, w] : k.covisibility) {
    (void)w;
    minScore = std::min(minScore, Vocabulary::score(k.bow, map.keyframe(other).bow));
  }
  if (k.covisibility.empty()) minScore = 0;
  out.minScore = minScore;
  db.query(
      k.bow, [&](int c) { return c == kf || map.keyframe(c).bad || k.covisibility.count(c) != 0; }, found_,
      o_.commonWords);
  const std::vector<int> candidates = bestOfGroups(map, found_, minScore, o_);
  out.queried = static_cast<int>(candidates.size());

  // Step 4: temporal consistency of the candidates' groups.
  std::vector<Group> current;
  for (int c : candidates) {
    Group g;
    g.keyframes = map.covisible(c, map.keyframe(c).covisibility.size());
    g.keyframes.push_back(c);
    std::sort(g.keyframes.begin(), g.keyframes.end());
    int consistency = 0;
    for (const Group& previous : groups_) {
      std::vector<int> shared;
      std::set_intersection(g.keyframes.begin(), g.keyframes.end(), previous.keyframes.begin(),
                            previous.keyframes.end(), std::back_inserter(shared));
      if (!shared.empty()) consistency = std::max(consistency, previous.consistency + 1);
    }
    g.consistency = consistency;
    if (consistency >= o_.consistency - 1) out.candidates.push_back(c);
    current.push_back(std::move(g));
  }
  groups_ = std::move(current);
  return out;
}

void LoopDetector::closed(int kf) {
  lastLoop_ = kf;
  groups_.clear();
}

std::vector<int> relocalisationCandidates(const Map& map, const KeyFrameDatabase& db, const BowVector& bow,
                                          const LoopDetectorOptions& o) {
  std::vector<KeyFrameDatabase::Candidate> found;
  db.query(
      bow, [&](int c) { return map.keyframe(c).bad; }, found, o.commonWords);
  return bestOfGroups(map, found, 0, o);
}

}  // namespace explorb::slam
