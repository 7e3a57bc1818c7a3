#include "firmware_app/slam/place/KeyFrameDatabase.hpp"

#include <algorithm>
#include <cassert>

namespace explorb::slam {

void KeyFrameDatabase::add(int keyframe, const BowVector& bow) {
  assert(keyframe >= 0);
  if (this->bow(keyframe) == &bow) return;  // its own words again
  erase(keyframe);
  const auto kf = static_cast<std::size_t>(keyframe);
  if (kf >= bows_.size()) {
    bows_.resize(kf + 1);
    present_.resize(kf + 1, 0);
  }
  bows_[kf] = bow;
  present_[kf] = 1;
  ++size_;
  for (const auto& [word, weight] : bow.words) {
    (void)weight;
    if (word >= index_.size()) index_.resize(static_cast<std::size_t>(word) + 1);
    index_[word].push_back(keyframe);
  }
}

void KeyFrameDatabase::erase(int keyframe) {
  if (bow(keyframe) == nullptr) return;
  const auto kf = static_cast<std::size_t>(keyframe);
  for (const auto& [word, weight] : bows_[kf].words) {
    (void)weight;
    std::vector<int>& list = index_[word];
    const auto it = std::find(list.begin(), list.end(), keyframe);
    if (it != list.end()) {
      *it = list.back();
      list.pop_back();
    }
  }
  bows_[kf].words.clear();
  present_[kf] = 0;
  --size_;
}

const BowVector* KeyFrameDatabase::bow(int keyframe) const {
  if (keyframe < 0 || static_cast<std::size_t>(keyframe) >= present_.size() ||
      present_[static_cast<std::size_t>(keyframe)] == 0) {
    return nullptr;
  }
  return &bows_[static_cast<std::size_t>(keyframe)];
}

void KeyFrameDatabase::query(const BowVector& bow, const std::function<bool(int)>& exclude, std::vector<Candidate>& out,
                             double commonShare) const {
  out.clear();
  // slot[kf]: 0 not met yet, -1 excluded, else 1 + its index in out.
  std::vector<int> slot(bows_.size(), 0);
  for (const auto& [word, weight] : bow.words) {
    (void)weight;
    if (word >= index_.size()) continue;
    for (int kf : index_[word]) {
      int& s = slot[static_cast<std::size_t>(kf)];
      if (s == 0) {
        if (exclude && exclude(kf)) {
          s = -1;
          continue;
        }
        out.push_back({kf, 0, 0.0});
        s = static_cast<int>(out.size());
      }
      if (s > 0) ++out[static_cast<std::size_t>(s - 1)].commonWords;
    }
  }
  if (commonShare > 0) {
    int most = 0;
    for (const Candidate& c : out) most = std::max(most, c.commonWords);
    std::erase_if(out, [&](const Candidate& c) { return c.commonWords <= commonShare * most; });
  }
  for (Candidate& c : out) c.score = Vocabulary::score(bow, bows_[static_cast<std::size_t>(c.keyframe)]);
}

}  // namespace explorb::slam
