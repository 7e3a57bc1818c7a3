#pragma once
// Place recognition by appearance (issue 7): a vocabulary of binary visual words, the hierarchical
// k-majority tree of Galvez-Lopez & Tardos, "Bags of Binary Words for Fast Place Recognition in
// Image Sequences" (T-RO 2012), over the 256-bit ORB descriptors of features/OrbExtractor. A
// descriptor's word is the leaf reached by descending greedily (nearest child in Hamming distance)
// from the root; an image becomes a tf-idf weighted bag of words (BowVector), which the inverted
// index (KeyFrameDatabase) and the L1 score compare, and a FeatureVector that restricts descriptor
// matching between two views to keypoints under the same tree node.
//
// The tree is stored flat, in breadth-first order: node 0 is the root, the children of a node are
// contiguous (so a descent reads k adjacent 32-byte centres per level), and each node keeps its
// centre as four 64-bit words compared by popcount. Leaves are the words, numbered in node order.
// A node holding one distinct descriptor is not split further, so leaves may lie above the last
// level.
//
// Real-time use: load() at start-up; transform() and word() allocate nothing once the caller's
// buffers have grown and are safe to call from several threads on one const Vocabulary.
//
// The shipped vocabulary (orb-vocabulary.bin beside this file; defaultVocabularyFile()) was made
// from simulator drives through both AWS worlds (the held-out 7scenes-50 was not used), from the
// source tree, with:
//   build/bin/explorb-sim drive --world house --path ../shared/data/worlds/small-house/routes/route.yaml
//       --duration 100 --out /tmp/voc-house
//   printf '1.64 1.58\n5.10 0.88\n6.15 -6.42\n1.90 -0.38\n-6.32 -0.93\n-3.84 -5.32\n-7.34
//   -5.42\n-3.40 2.22\n-6.80 5.45\n-3.35 5.79\n'
//       > /tmp/bookstore-route.txt
//   build/bin/explorb-sim drive --world bookstore --path /tmp/bookstore-route.txt --duration 85 --out
//   /tmp/voc-bookstore build/bin/explorb-vocab-train --out firmware_app/slam/place/orb-vocabulary.bin --k 10 --levels 4
//       --every 10 --seed 1 /tmp/voc-house /tmp/voc-bookstore
// 557 images (301 + 256), 509,255 descriptors, 10,000 words, 440,032 bytes; training 5.4 s (plus
// 9.5 s of ORB extraction) on one core. explorb-sim drive writes nothing when its path follower
// stalls, as it does where these routes double back (the house's 4th waypoint, the bookstore's 1st
// and (6.15, -6.42)): the durations end both drives before that, and the bookstore route is
// route.yaml's waypoints 2 to 12 without the 5th (which the planner skips as unreachable).
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace explorb::slam {

using WordId = std::uint32_t;

// tf-idf weighted, sorted by word, L1-normalised (weights sum to 1). Reused buffers.
struct BowVector {
  std::vector<std::pair<WordId, float>> words;
};

// For matching: (node at `levelsUp` levels above the leaves, keypoint index), sorted by (node, keypoint):
// two frames' keypoints are only compared when they fall under the same node (DBoW2's FeatureVector).
// Every descriptor row has an entry, also those whose word carries no weight.
struct FeatureVector {
  std::vector<std::pair<std::uint32_t, int>> entries;
};

// The path compiled into the binary: ${PROJECT_SOURCE_DIR}/firmware_app/slam/place/orb-vocabulary.bin.
[[nodiscard]] const char* defaultVocabularyFile() noexcept;

class Vocabulary {
 public:
  static constexpr int kMaxK = 64;  // branching factor limits of train() and load()
  static constexpr int kMaxLevels = 10;

  Vocabulary() = default;  // empty: words() == 0

  // k-majority (k-medians in Hamming space, bitwise majority as the centre, k-means++ seeding,
  // deterministic for a seed on every platform) level by level; idf weight of each word =
  // log(N / n_i) over the N training images (one descriptor matrix per image, rows x 32 CV_8UC1;
  // an image may be empty), n_i = images with a descriptor whose descent ends in word i (a word no
  // training image reaches gets log N). Throws std::invalid_argument for k outside [2, kMaxK],
  // levels outside [1, kMaxLevels], a matrix of another shape or type, or no descriptor at all.
  static Vocabulary train(const std::vector<cv::Mat>& images, int k, int levels, std::uint32_t seed = 1);

  // Binary file; load fails with a message naming the file and what is wrong (not found, bad magic,
  // truncated, inconsistent sizes, checksum mismatch). save writes to a temporary file and renames
  // it (nothing half-written); returns "" on success else the error.
  static std::variant<Vocabulary, std::string> load(const std::string& path);
  [[nodiscard]] std::string save(const std::string& path) const;

  // Words of every descriptor row (greedy descent, Hamming distance), into bow (and fv if not null).
  // Words whose idf is 0 (seen in every training image) carry no information and are left out of
  // bow. fv's node is the ancestor at depth levels() - levelsUp (the root when that is <= 0; the
  // leaf itself when the leaf is shallower). No allocation once bow/fv buffers have grown.
  // descriptors: rows x 32 CV_8UC1 (anything else, or an empty vocabulary, gives empty vectors).
  void transform(const cv::Mat& descriptors, BowVector& bow, FeatureVector* fv = nullptr, int levelsUp = 2) const;
  // The word of one 1 x 32 CV_8UC1 descriptor; 0 for an empty vocabulary.
  [[nodiscard]] WordId word(const cv::Mat& descriptorRow) const;

  // DBoW2's L1 score of two L1-normalised vectors: 1 - 0.5 * |a - b|_1, in [0, 1]; computed as the
  // sum over shared words of min(a_i, b_i), which is the same for L1-normalised vectors.
  [[nodiscard]] static double score(const BowVector& a, const BowVector& b);

  [[nodiscard]] int words() const noexcept { return static_cast<int>(idf_.size()); }
  [[nodiscard]] int k() const noexcept { return k_; }
  [[nodiscard]] int levels() const noexcept { return levels_; }

 private:
  friend class VocabularyBuilder;  // the training (Vocabulary.cpp)

  // The leaf reached from the root by a 256-bit descriptor; `stopDepth`'s node (see transform) into `node`.
  [[nodiscard]] std::uint32_t descend(const std::uint64_t* q, int stopDepth, std::uint32_t& node) const noexcept;
  void index();  // firstChild_ and wordOf_ from childCount_ (breadth-first layout)

  int k_{0}, levels_{0};
  std::vector<std::uint64_t> centres_;     // 4 per node; the root's is unused (zero)
  std::vector<std::uint32_t> childCount_;  // per node, 0 = leaf
  std::vector<std::uint32_t> firstChild_;  // per node: children are [firstChild, firstChild + childCount)
  std::vector<std::uint32_t> wordOf_;      // per node: its word if a leaf
  std::vector<float> idf_;                 // per word
};

}  // namespace explorb::slam
