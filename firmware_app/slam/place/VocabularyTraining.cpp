// Vocabulary::train: the hierarchical k-majority clustering of Galvez-Lopez & Tardos (2012),
// level by level. Every node of a level is split into at most k children by k-medians in Hamming
// space: k-means++ seeding (the next centre drawn with probability proportional to the squared
// distance to the nearest chosen one), then alternating nearest-centre assignment and bitwise
// majority centres until no assignment changes (or kMaxIterations). A node with at most k
// descriptors gets one child per distinct descriptor; a node with one distinct descriptor is a leaf.
//
// Determinism: the random draws use std::mt19937_64's raw output (its sequence is fixed by the
// standard, unlike the std:: distributions), one generator per node seeded from (seed, node), and
// every tie goes to the lowest index, so a seed gives the same tree everywhere.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "firmware_app/slam/place/Hamming.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"

namespace explorb::slam {
namespace {

constexpr int kMaxIterations = 50;

// Centres are kept flat, 4 words each, as the Vocabulary keeps them.
using Centres = std::vector<std::uint64_t>;

std::uint32_t count(const Centres& c) { return static_cast<std::uint32_t>(c.size() / 4); }
void append(Centres& c, const std::uint64_t* d) { c.insert(c.end(), d, d + 4); }
int distance(const std::uint64_t* a, const std::uint64_t* b) { return hamming::nearest(a, b, 1).distance; }

}  // namespace

class VocabularyBuilder {
 public:
  VocabularyBuilder(const std::vector<std::uint64_t>& data, int k, std::uint32_t seed)
      : data_(data), k_(k), seed_(seed) {}

  // Grows the tree of `v` (holding the root only) to `levels`, breadth-first.
  void build(Vocabulary& v, int levels) {
    const std::size_t n = data_.size() / 4;
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0U);
    ranges_.assign(1, {0, n});
    std::size_t levelBegin = 0, levelEnd = 1;
    for (int depth = 0; depth < levels; ++depth) {
      for (std::size_t node = levelBegin; node < levelEnd; ++node) split(v, node);
      levelBegin = levelEnd;
      levelEnd = v.childCount_.size();
    }
  }

 private:
  struct Range {
    std::size_t begin, end;  // into order_
  };

  [[nodiscard]] const std::uint64_t* descriptor(std::size_t member) const { return &data_[4 * order_[member]]; }

  // Splits `node` into children appended to v; its members are reordered child by child.
  void split(Vocabulary& v, std::size_t node) {
    const Range r = ranges_[node];
    const std::size_t m = r.end - r.begin;
    if (m < 2) return;
    Centres centres;
    std::vector<std::uint32_t> label(m);
    if (m <= static_cast<std::size_t>(k_))
      distinct(r, centres, label);
    else
      kMajority(node, r, centres, label);
    // Drop empty clusters, then order the members by cluster (stable: deterministic).
    const std::uint32_t clusters = count(centres);
    std::vector<std::size_t> size(clusters, 0);
    for (std::uint32_t l : label) ++size[l];
    std::vector<std::uint32_t> renumber(clusters, 0);
    std::uint32_t children = 0;
    for (std::size_t c = 0; c < clusters; ++c) {
      if (size[c] > 0) renumber[c] = children++;
    }
    if (children < 2) return;                                      // one distinct descriptor: a leaf
    std::vector<std::size_t> start(std::size_t{children} + 1, 0);  // child c owns order_[start[c], start[c + 1])
    start[0] = r.begin;
    for (std::size_t c = 0; c < clusters; ++c) {
      if (size[c] > 0) start[renumber[c] + 1] = size[c];
    }
    for (std::size_t c = 1; c <= children; ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> sorted(m);
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < m; ++i) sorted[fill[renumber[label[i]]]++ - r.begin] = order_[r.begin + i];
    std::copy(sorted.begin(), sorted.end(), order_.begin() + static_cast<std::ptrdiff_t>(r.begin));

    v.childCount_[node] = children;
    for (std::size_t c = 0; c < clusters; ++c) {
      if (size[c] == 0) continue;
      append(v.centres_, &centres[4 * c]);
      v.childCount_.push_back(0);
      const std::uint32_t child = renumber[c];
      ranges_.push_back({start[child], start[child + 1]});
    }
  }

  // At most k members: one cluster per distinct descriptor, in order of first appearance.
  void distinct(const Range& r, Centres& centres, std::vector<std::uint32_t>& label) const {
    for (std::size_t i = r.begin; i < r.end; ++i) {
      const std::uint64_t* d = descriptor(i);
      std::uint32_t c = 0;
      while (c < count(centres) && distance(&centres[4 * c], d) != 0) ++c;
      if (c == count(centres)) append(centres, d);
      label[i - r.begin] = c;
    }
  }

  void kMajority(std::size_t node, const Range& r, Centres& centres, std::vector<std::uint32_t>& label) const {
    const std::size_t m = r.end - r.begin;
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed_) * 0x9E3779B97F4A7C15ULL + node);
    // k-means++ seeding.
    append(centres, descriptor(r.begin + rng() % m));
    std::vector<std::uint64_t> d2(m);
    for (std::size_t i = 0; i < m; ++i) {
      const auto d = static_cast<std::uint64_t>(distance(centres.data(), descriptor(r.begin + i)));
      d2[i] = d * d;
    }
    while (count(centres) < static_cast<std::uint32_t>(k_)) {
      const std::uint64_t total = std::accumulate(d2.begin(), d2.end(), std::uint64_t{0});
      if (total == 0) break;  // fewer distinct descriptors than k
      const std::uint64_t pick = rng() % total;
      std::size_t i = 0;
      for (std::uint64_t sum = d2[0]; sum <= pick; sum += d2[++i]) {
      }
      append(centres, descriptor(r.begin + i));
      const std::uint64_t* added = &centres[centres.size() - 4];
      for (std::size_t j = 0; j < m; ++j) {
        const auto d = static_cast<std::uint64_t>(distance(added, descriptor(r.begin + j)));
        d2[j] = std::min(d2[j], d * d);
      }
    }
    // Lloyd iterations with the bitwise majority as the centre (the Hamming k-median).
    const std::uint32_t k = count(centres);
    assign(r, centres, label);
    std::vector<std::uint32_t> ones(std::size_t{k} * 256), members(k);
    for (int it = 0; it < kMaxIterations; ++it) {
      std::fill(ones.begin(), ones.end(), 0U);
      std::fill(members.begin(), members.end(), 0U);
      for (std::size_t i = 0; i < m; ++i) {
        const std::uint64_t* d = descriptor(r.begin + i);
        std::uint32_t* o = &ones[256 * std::size_t{label[i]}];
        ++members[label[i]];
        for (int w = 0; w < 4; ++w) {
          for (std::uint64_t x = d[w]; x != 0; x &= x - 1) ++o[64 * w + std::countr_zero(x)];
        }
      }
      for (std::size_t c = 0; c < k; ++c) {
        if (members[c] == 0) continue;  // an emptied cluster keeps its centre
        std::uint64_t* centre = &centres[4 * c];
        std::fill(centre, centre + 4, 0ULL);
        for (std::size_t bit = 0; bit < 256; ++bit) {
          if (2 * ones[256 * c + bit] > members[c]) centre[bit / 64] |= 1ULL << (bit % 64);
        }
      }
      if (!assign(r, centres, label)) break;
    }
  }

  // Nearest centre of every member (ties: the lowest index); whether any label changed.
  bool assign(const Range& r, const Centres& centres, std::vector<std::uint32_t>& label) const {
    bool changed = false;
    for (std::size_t i = r.begin; i < r.end; ++i) {
      const std::uint32_t c = hamming::nearest(descriptor(i), centres.data(), count(centres)).index;
      changed = changed || label[i - r.begin] != c;
      label[i - r.begin] = c;
    }
    return changed;
  }

  const std::vector<std::uint64_t>& data_;  // 4 words per training descriptor
  int k_;
  std::uint32_t seed_;
  std::vector<std::uint32_t> order_;  // descriptor indices, each node's members contiguous
  std::vector<Range> ranges_;         // per node
};

Vocabulary Vocabulary::train(const std::vector<cv::Mat>& images, int k, int levels, std::uint32_t seed) {
  if (k < 2 || k > kMaxK)
    throw std::invalid_argument("Vocabulary::train: k must be in [2, " + std::to_string(kMaxK) + "]");
  if (levels < 1 || levels > kMaxLevels) {
    throw std::invalid_argument("Vocabulary::train: levels must be in [1, " + std::to_string(kMaxLevels) + "]");
  }
  std::vector<std::uint64_t> data;
  std::vector<std::size_t> imageEnd;  // descriptor count after each image
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& d = images[i];
    if (!d.empty() && (d.type() != CV_8UC1 || d.cols != 32)) {
      throw std::invalid_argument("Vocabulary::train: image " + std::to_string(i) +
                                  " is not an N x 32 CV_8UC1 descriptor matrix");
    }
    for (int r = 0; r < d.rows; ++r) {
      std::uint64_t q[4];
      std::memcpy(q, d.ptr<std::uint8_t>(r), sizeof q);
      data.insert(data.end(), q, q + 4);
    }
    imageEnd.push_back(data.size() / 4);
  }
  if (data.empty()) throw std::invalid_argument("Vocabulary::train: no descriptors");

  Vocabulary v;
  v.k_ = k;
  v.levels_ = levels;
  v.centres_.assign(4, 0);
  v.childCount_.assign(1, 0);
  VocabularyBuilder(data, k, seed).build(v, levels);
  if (v.childCount_[0] == 0) {  // one distinct descriptor: the root's only word is that one
    v.childCount_[0] = 1;
    v.centres_.insert(v.centres_.end(), data.begin(), data.begin() + 4);
    v.childCount_.push_back(0);
  }
  v.index();

  // idf = log(N / n_i), n_i = training images with a descriptor whose descent ends in word i.
  const std::size_t words = static_cast<std::size_t>(std::count(v.childCount_.begin(), v.childCount_.end(), 0U));
  std::vector<std::uint32_t> seenIn(words, 0);
  std::vector<std::size_t> lastImage(words, images.size());
  std::size_t descriptorIndex = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    for (; descriptorIndex < imageEnd[i]; ++descriptorIndex) {
      std::uint32_t node = 0;
      const WordId w = v.wordOf_[v.descend(&data[4 * descriptorIndex], 0, node)];
      if (lastImage[w] != i) {
        lastImage[w] = i;
        ++seenIn[w];
      }
    }
  }
  const double n = static_cast<double>(images.size());
  v.idf_.resize(words);
  for (std::size_t w = 0; w < words; ++w)
    v.idf_[w] = static_cast<float>(std::log(n / std::max(1.0, static_cast<double>(seenIn[w]))));
  return v;
}

}  // namespace explorb::slam
