#pragma once
// The inverted index of place recognition (Galvez-Lopez & Tardos 2012; ORB-SLAM2's
// KeyFrameDatabase): for every word, the keyframes whose bag of words holds it, so that a query
// visits only the keyframes sharing a word with it rather than the whole map. Loop detection and
// relocalisation filter and group the candidates (loop/LoopDetector); this class only finds and
// scores them.
//
// Keyframes are the Map's indices (small, dense, >= 0). Not synchronised: the owner serialises
// add/erase against queries; concurrent const queries are safe. A query allocates one table of
// keyframes.size() ints; `out` reuses its capacity.
#include <cstddef>
#include <functional>
#include <vector>

#include "firmware_app/slam/place/Vocabulary.hpp"

namespace explorb::slam {

class KeyFrameDatabase {
 public:
  // Keeps its own copy of bow; adding a keyframe again replaces its words.
  void add(int keyframe, const BowVector& bow);
  // Culled keyframes leave the index (no-op for one not in it).
  void erase(int keyframe);
  // Null if not in it.
  [[nodiscard]] const BowVector* bow(int keyframe) const;

  struct Candidate {
    int keyframe;
    int commonWords;
    double score;
  };
  // Every indexed keyframe sharing at least one word with `bow`, except those with exclude(kf) true
  // (called once per keyframe met), with its number of shared words and its score
  // (Vocabulary::score) against `bow`; unsorted. `out` is cleared first. With `commonShare` > 0
  // only those sharing more than commonShare times the most any shares are kept and scored
  // (ORB-SLAM2 scores no others: on the bookstore's 1,400 keyframes nearly every one shares a word).
  void query(const BowVector& bow, const std::function<bool(int)>& exclude, std::vector<Candidate>& out,
             double commonShare = 0) const;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }

 private:
  std::vector<std::vector<int>> index_;  // word -> keyframes holding it (unordered)
  std::vector<BowVector> bows_;          // by keyframe
  std::vector<char> present_;            // by keyframe
  std::size_t size_{0};
};

}  // namespace explorb::slam
