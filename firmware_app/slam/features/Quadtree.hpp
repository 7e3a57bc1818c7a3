#pragma once
// Spreads the keypoints of one pyramid level over the image: a quadtree over the detection area is
// refined breadth-first (coarsest nodes first; within the last depth, the nodes holding the most
// keypoints first), splitting only nodes with more than one keypoint, until it has the target number
// of non-empty nodes or nothing is left to split. Each node then keeps its strongest keypoint (highest
// response). Dense corners so cannot crowd out the rest of the image, and textured regions still get
// more keypoints than bland ones.
//
// All buffers are reserved at construction; distribute() allocates nothing while the candidate count
// stays within the capacity given there.
#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

namespace explorb::slam {

class QuadtreeDistributor {
 public:
  // maxCandidates: most keypoints one call will see; maxTarget: largest target.
  QuadtreeDistributor(std::size_t maxCandidates, std::size_t maxTarget);

  // Keeps at most `target` of `candidates` (all inside `area`, same coordinates) and writes them to
  // `kept` (cleared first; its capacity is reused). Fewer than `target` when there are not enough
  // candidates or they cannot be separated. Deterministic: ties go to the earlier candidate.
  void distribute(const std::vector<cv::KeyPoint>& candidates, const cv::Rect2f& area, int target,
                  std::vector<cv::KeyPoint>& kept);

 private:
  struct Node {
    float x0, y0, x1, y1;  // extent
    int begin, end;        // range of order_ holding this node's candidates
    int depth;
    [[nodiscard]] int count() const { return end - begin; }
  };

  // Adds a non-empty node to the heap of splittable nodes or to the leaves.
  void add(const Node& node);
  void split(const Node& node, const std::vector<cv::KeyPoint>& candidates);

  std::vector<int> order_;    // candidate indices, partitioned so that every node owns a range
  std::vector<Node> open_;    // heap of nodes that can still be split
  std::vector<Node> leaves_;  // nodes with one keypoint, or too small to split
};

}  // namespace explorb::slam
