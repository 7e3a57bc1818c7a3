// The vocabulary's use (descent, bags of words, the L1 score) and its file. Training is in
// VocabularyTraining.cpp.
//
// File layout (integers little-endian, whatever the host):
//   "EXORBVOC"  u32 version (1)  u32 k  u32 levels  u32 nodes  u32 words
//   nodes x { u32 children, 32 bytes centre }   breadth-first: node 0 is the root, the children of
//                                               node n follow those of node n - 1
//   words x f32 idf                             (IEEE 754 bits as u32)
//   u64 FNV-1a of every byte before it
// The layout is implied by the child counts alone, so a file cannot describe a cyclic or dangling
// tree: load() checks that the counts add up, that every node lies within `levels` of the root and
// that the leaves are exactly the words.
#include "firmware_app/slam/place/Vocabulary.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "drivers/formats/AtomicFile.hpp"
#include "firmware_app/slam/place/Hamming.hpp"

#ifndef EXPLORB_VOCABULARY_FILE
#define EXPLORB_VOCABULARY_FILE "orb-vocabulary.bin"
#endif

namespace explorb::slam {
namespace {

constexpr char kMagic[8] = {'E', 'X', 'O', 'R', 'B', 'V', 'O', 'C'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 5 * 4;
constexpr std::size_t kNodeBytes = 4 + 32;
constexpr std::size_t kChecksumBytes = 8;
constexpr std::uint32_t kMaxNodes = 1U << 26;  // far beyond any useful tree; keeps sizes from overflowing

std::uint64_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

void putU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
void putU64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
std::uint32_t getU32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint64_t getU64(const unsigned char* p) {
  return static_cast<std::uint64_t>(getU32(p)) | static_cast<std::uint64_t>(getU32(p + 4)) << 32;
}

}  // namespace

const char* defaultVocabularyFile() noexcept { return EXPLORB_VOCABULARY_FILE; }

void Vocabulary::index() {
  const std::size_t nodes = childCount_.size();
  firstChild_.assign(nodes, 0);
  wordOf_.assign(nodes, 0);
  std::uint32_t next = 1, words = 0;
  for (std::size_t n = 0; n < nodes; ++n) {
    firstChild_[n] = next;
    next += childCount_[n];
    if (childCount_[n] == 0) wordOf_[n] = words++;
  }
}

std::uint32_t Vocabulary::descend(const std::uint64_t* q, int stopDepth, std::uint32_t& node) const noexcept {
  std::uint32_t n = 0;
  node = 0;
  for (int depth = 1; childCount_[n] != 0; ++depth) {
    const std::uint32_t first = firstChild_[n];
    n = first + hamming::nearest(q, &centres_[4 * static_cast<std::size_t>(first)], childCount_[n]).index;
    if (depth <= stopDepth) node = n;
  }
  return n;
}

void Vocabulary::transform(const cv::Mat& descriptors, BowVector& bow, FeatureVector* fv, int levelsUp) const {
  bow.words.clear();
  if (fv != nullptr) fv->entries.clear();
  if (idf_.empty() || descriptors.empty() || descriptors.type() != CV_8UC1 || descriptors.cols != 32) return;
  const int stopDepth = levels_ - levelsUp;
  for (int r = 0; r < descriptors.rows; ++r) {
    std::uint64_t q[4];
    std::memcpy(q, descriptors.ptr<std::uint8_t>(r), sizeof q);
    std::uint32_t node = 0;
    const WordId w = wordOf_[descend(q, stopDepth, node)];
    if (idf_[w] > 0) bow.words.emplace_back(w, idf_[w]);
    if (fv != nullptr) fv->entries.emplace_back(node, r);
  }
  // tf-idf: a word seen c times weighs c * idf before normalisation (the 1 / rows of tf cancels).
  auto& v = bow.words;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t out = 0;
  double total = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (out > 0 && v[out - 1].first == v[i].first)
      v[out - 1].second += v[i].second;
    else
      v[out++] = v[i];
    total += static_cast<double>(v[i].second);
  }
  v.resize(out);
  for (auto& [w, x] : v) x = static_cast<float>(static_cast<double>(x) / total);
  if (fv != nullptr) std::sort(fv->entries.begin(), fv->entries.end());
}

WordId Vocabulary::word(const cv::Mat& descriptorRow) const {
  if (idf_.empty() || descriptorRow.type() != CV_8UC1 || descriptorRow.total() != 32) return 0;
  std::uint64_t q[4];
  std::memcpy(q, descriptorRow.ptr<std::uint8_t>(0), sizeof q);
  std::uint32_t node = 0;
  return wordOf_[descend(q, 0, node)];
}

double Vocabulary::score(const BowVector& a, const BowVector& b) {
  // 1 - |a - b|_1 / 2 = sum over shared words of min(a_i, b_i) when both sum to 1 (DBoW2's L1Scoring).
  double s = 0;
  auto i = a.words.begin(), j = b.words.begin();
  while (i != a.words.end() && j != b.words.end()) {
    if (i->first < j->first)
      ++i;
    else if (j->first < i->first)
      ++j;
    else
      s += static_cast<double>(std::min((i++)->second, (j++)->second));
  }
  return std::clamp(s, 0.0, 1.0);
}

std::string Vocabulary::save(const std::string& path) const {
  if (idf_.empty()) return path + ": refusing to save an empty vocabulary";
  std::string buf(kMagic, sizeof kMagic);
  buf.reserve(kHeaderBytes + childCount_.size() * kNodeBytes + idf_.size() * 4 + kChecksumBytes);
  for (std::uint32_t v : {kVersion, static_cast<std::uint32_t>(k_), static_cast<std::uint32_t>(levels_),
                          static_cast<std::uint32_t>(childCount_.size()), static_cast<std::uint32_t>(idf_.size())}) {
    putU32(buf, v);
  }
  for (std::size_t n = 0; n < childCount_.size(); ++n) {
    putU32(buf, childCount_[n]);
    char centre[32];
    std::memcpy(centre, &centres_[4 * n], sizeof centre);  // the descriptor's bytes, in their order
    buf.append(centre, sizeof centre);
  }
  for (float w : idf_) putU32(buf, std::bit_cast<std::uint32_t>(w));
  putU64(buf, fnv1a(reinterpret_cast<const unsigned char*>(buf.data()), buf.size()));

  return formats::writeFileAtomically(path, buf);
}

std::variant<Vocabulary, std::string> Vocabulary::load(const std::string& path) {
  const auto fail = [&](const std::string& what) { return std::variant<Vocabulary, std::string>(path + ": " + what); };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail("not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::string("cannot open (") + std::strerror(errno) + ")");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail("read error");
  const std::size_t size = bytes.size();
  const unsigned char* p = bytes.data();

  if (size >= sizeof kMagic && std::memcmp(p, kMagic, sizeof kMagic) != 0)
    return fail("bad magic (not an explorb ORB vocabulary)");
  if (size < kHeaderBytes) return fail("truncated (" + std::to_string(size) + " bytes, shorter than the header)");
  const std::uint32_t version = getU32(p + 8), k = getU32(p + 12), levels = getU32(p + 16), nodes = getU32(p + 20),
                      words = getU32(p + 24);
  if (version != kVersion) return fail("unsupported version " + std::to_string(version) + " (expected 1)");
  if (k < 2 || k > kMaxK || levels < 1 || levels > kMaxLevels || nodes < 2 || nodes > kMaxNodes || words < 1 ||
      words >= nodes) {
    return fail("inconsistent sizes in the header (k " + std::to_string(k) + ", levels " + std::to_string(levels) +
                ", nodes " + std::to_string(nodes) + ", words " + std::to_string(words) + ")");
  }
  const std::size_t expected = kHeaderBytes + nodes * kNodeBytes + words * std::size_t{4} + kChecksumBytes;
  if (size < expected) {
    return fail("truncated (" + std::to_string(size) + " bytes, the header announces " + std::to_string(expected) +
                ")");
  }
  if (size > expected) {
    return fail("inconsistent sizes (" + std::to_string(size) + " bytes, the header announces " +
                std::to_string(expected) + ")");
  }
  if (fnv1a(p, size - kChecksumBytes) != getU64(p + size - kChecksumBytes))
    return fail("checksum mismatch (corrupted)");

  Vocabulary v;
  v.k_ = static_cast<int>(k);
  v.levels_ = static_cast<int>(levels);
  v.childCount_.resize(nodes);
  v.centres_.resize(4 * std::size_t{nodes});
  const unsigned char* q = p + kHeaderBytes;
  for (std::size_t n = 0; n < nodes; ++n, q += kNodeBytes) {
    v.childCount_[n] = getU32(q);
    std::memcpy(&v.centres_[4 * n], q + 4, 32);
  }
  // Breadth-first layout: the children of node n start right after those of node n - 1; each
  // child's depth is its parent's plus one, which a later node can never be (so no cycles).
  const auto inconsistent = [&](const std::string& what) { return fail("inconsistent sizes (" + what + ")"); };
  const auto str = [](auto x) { return std::to_string(x); };
  std::vector<std::uint32_t> depth(nodes, 0);
  std::uint64_t next = 1, leaves = 0;
  for (std::size_t n = 0; n < nodes; ++n) {
    const std::uint32_t c = v.childCount_[n];
    if (c > k) return inconsistent("node " + str(n) + " has " + str(c) + " children, k is " + str(k));
    if (c == 0)
      ++leaves;
    else if (next <= n || next + c > nodes)
      return inconsistent("the children of node " + str(n) + " are out of range");
    else if (depth[n] + 1 > levels)
      return inconsistent("node " + str(n) + " is deeper than " + str(levels) + " levels");
    for (std::uint32_t i = 0; i < c; ++i) depth[next + i] = depth[n] + 1;
    next += c;
  }
  if (next != nodes) return inconsistent("the child counts cover " + str(next) + " of " + str(nodes) + " nodes");
  if (leaves != words) return inconsistent(str(leaves) + " leaves for " + str(words) + " words");
  v.idf_.resize(words);
  for (std::size_t w = 0; w < words; ++w, q += 4) {
    v.idf_[w] = std::bit_cast<float>(getU32(q));
    if (!std::isfinite(v.idf_[w]) || v.idf_[w] < 0)
      return inconsistent("the idf of word " + str(w) + " is not a finite weight >= 0");
  }
  v.index();
  return v;
}

}  // namespace explorb::slam
