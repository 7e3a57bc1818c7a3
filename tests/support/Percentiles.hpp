#pragma once
// The benchmarks' summary of a set of timings: median, 99th percentile (nearest rank), maximum,
// and how many there were; `whenEmpty` for every figure of an empty set.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace explorb::test {

struct Percentiles {
  double p50{0}, p99{0}, max{0};
  std::size_t runs{0};
};

inline Percentiles percentiles(std::vector<double> v, double whenEmpty = 0) {
  if (v.empty()) return {whenEmpty, whenEmpty, whenEmpty, 0};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)], v.back(), v.size()};
}

}  // namespace explorb::test
