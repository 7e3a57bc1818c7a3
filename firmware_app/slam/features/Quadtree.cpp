// Quadtree spreading of keypoints; see Quadtree.hpp.
#include "firmware_app/slam/features/Quadtree.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::slam {
namespace {

// Heap order: a node is split before another if it is shallower, then if it holds more keypoints.
bool splitsLater(int depthA, int countA, int depthB, int countB) {
  return depthA != depthB ? depthA > depthB : countA < countB;
}

// A node narrower or shorter than this is a leaf: keeps splitting from looping on coincident points.
constexpr float kMinNodeExtent = 1.0F;

}  // namespace

QuadtreeDistributor::QuadtreeDistributor(std::size_t maxCandidates, std::size_t maxTarget) {
  order_.reserve(maxCandidates);
  // Every node split adds at most 3 nodes, and splitting stops at the target: at most target + 3
  // nodes, plus the initial strips.
  open_.reserve(maxTarget + 64);
  leaves_.reserve(maxTarget + 64);
}

void QuadtreeDistributor::add(const Node& node) {
  if (node.count() == 0) return;
  if (node.count() == 1 || node.x1 - node.x0 < kMinNodeExtent || node.y1 - node.y0 < kMinNodeExtent) {
    leaves_.push_back(node);
    return;
  }
  open_.push_back(node);
  std::push_heap(open_.begin(), open_.end(),
                 [](const Node& a, const Node& b) { return splitsLater(a.depth, a.count(), b.depth, b.count()); });
}

void QuadtreeDistributor::split(const Node& node, const std::vector<cv::KeyPoint>& candidates) {
  const float xm = 0.5F * (node.x0 + node.x1);
  const float ym = 0.5F * (node.y0 + node.y1);
  const auto first = order_.begin() + node.begin;
  const auto last = order_.begin() + node.end;
  const auto top = [&](int i) { return candidates[static_cast<std::size_t>(i)].pt.y < ym; };
  const auto left = [&](int i) { return candidates[static_cast<std::size_t>(i)].pt.x < xm; };
  // stable_partition would allocate; std::partition is in place and still deterministic.
  const auto midY = std::partition(first, last, top);
  const auto midTop = std::partition(first, midY, left);
  const auto midBottom = std::partition(midY, last, left);
  const auto index = [&](std::vector<int>::iterator it) { return static_cast<int>(it - order_.begin()); };
  const int d = node.depth + 1;
  add(Node{node.x0, node.y0, xm, ym, node.begin, index(midTop), d});
  add(Node{xm, node.y0, node.x1, ym, index(midTop), index(midY), d});
  add(Node{node.x0, ym, xm, node.y1, index(midY), index(midBottom), d});
  add(Node{xm, ym, node.x1, node.y1, index(midBottom), node.end, d});
}

void QuadtreeDistributor::distribute(const std::vector<cv::KeyPoint>& candidates, const cv::Rect2f& area, int target,
                                     std::vector<cv::KeyPoint>& kept) {
  kept.clear();
  open_.clear();
  leaves_.clear();
  if (target <= 0 || candidates.empty() || area.width <= 0.0F || area.height <= 0.0F) return;

  const int n = static_cast<int>(candidates.size());
  order_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order_[static_cast<std::size_t>(i)] = i;

  // Roots: vertical strips about as wide as the area is high, so the nodes stay roughly square.
  const int strips = std::max(1, static_cast<int>(std::lround(area.width / area.height)));
  const float stripWidth = area.width / static_cast<float>(strips);
  auto begin = order_.begin();
  for (int s = 0; s < strips; ++s) {
    const float x0 = area.x + static_cast<float>(s) * stripWidth;
    const float x1 = s + 1 == strips ? area.x + area.width : x0 + stripWidth;
    const auto end = s + 1 == strips ? order_.end() : std::partition(begin, order_.end(), [&](int i) {
      return candidates[static_cast<std::size_t>(i)].pt.x < x1;
    });
    add(Node{x0, area.y, x1, area.y + area.height, static_cast<int>(begin - order_.begin()),
             static_cast<int>(end - order_.begin()), 0});
    begin = end;
  }

  const auto heapOrder = [](const Node& a, const Node& b) {
    return splitsLater(a.depth, a.count(), b.depth, b.count());
  };
  while (!open_.empty() && open_.size() + leaves_.size() < static_cast<std::size_t>(target)) {
    std::pop_heap(open_.begin(), open_.end(), heapOrder);
    const Node node = open_.back();
    open_.pop_back();
    split(node, candidates);
  }

  // One keypoint per node: the strongest, ties to the lowest candidate index.
  const auto keepStrongest = [&](const Node& node) {
    int best = order_[static_cast<std::size_t>(node.begin)];
    for (int k = node.begin + 1; k < node.end; ++k) {
      const int i = order_[static_cast<std::size_t>(k)];
      const float r = candidates[static_cast<std::size_t>(i)].response;
      const float rb = candidates[static_cast<std::size_t>(best)].response;
      if (r > rb || (r == rb && i < best)) best = i;
    }
    kept.push_back(candidates[static_cast<std::size_t>(best)]);
  };
  for (const Node& node : leaves_) keepStrongest(node);
  for (const Node& node : open_) keepStrongest(node);

  // The last splits can overshoot the target by up to 3 nodes: drop the weakest.
  if (kept.size() > static_cast<std::size_t>(target)) {
    const auto stronger = [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      if (a.response != b.response) return a.response > b.response;
      return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
    };
    std::nth_element(kept.begin(), kept.begin() + target, kept.end(), stronger);
    kept.resize(static_cast<std::size_t>(target));
  }
}

}  // namespace explorb::slam
