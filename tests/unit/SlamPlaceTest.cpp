// Place recognition (firmware_app/slam/place): k-majority training recovers clustered synthetic
// descriptors, flat and hierarchical, deterministically for a seed; idf weights and the L1
// normalisation of bags of words; FeatureVector nodes by level; the L1 score; save/load round
// trip and every load error; the keyframe database's common-word counts, exclusion, erase and
// replace; the shipped vocabulary on real images (7scenes-50: nearby frames score higher than
// distant ones); transform allocates nothing once its buffers are warm.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "firmware_app/slam/features/OrbExtractor.hpp"
#include "firmware_app/slam/place/KeyFrameDatabase.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::slam {
namespace {

namespace fs = std::filesystem;

cv::Mat randomDescriptor(std::mt19937& rng) {
  cv::Mat d(1, 32, CV_8UC1);
  for (int i = 0; i < 32; ++i) d.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(rng() & 0xFFU);
  return d;
}

// `centre` with `bits` distinct bits flipped.
cv::Mat flipped(const cv::Mat& centre, int bits, std::mt19937& rng) {
  cv::Mat d = centre.clone();
  std::vector<int> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = i;
  std::shuffle(all.begin(), all.end(), rng);
  for (int i = 0; i < bits; ++i) {
    const int b = all[static_cast<std::size_t>(i)];
    d.at<std::uint8_t>(0, b / 8) ^= static_cast<std::uint8_t>(1U << (b % 8));
  }
  return d;
}

cv::Mat stack(const std::vector<cv::Mat>& rows) {
  cv::Mat m;
  cv::vconcat(rows, m);
  return m;
}

// `images` images, each with `perCluster` noisy samples (`bits` flipped) of every centre, or of
// every other centre on average with `halfOfThem` (so that words get idf weights above 0).
std::vector<cv::Mat> clusteredImages(const std::vector<cv::Mat>& centres, int images, int perCluster, int bits,
                                     std::mt19937& rng, bool halfOfThem = false) {
  std::vector<cv::Mat> out;
  for (int i = 0; i < images; ++i) {
    std::vector<cv::Mat> rows;
    for (const cv::Mat& c : centres) {
      if (halfOfThem && rng() % 2 == 0) continue;
      for (int s = 0; s < perCluster; ++s) rows.push_back(flipped(c, bits, rng));
    }
    out.push_back(stack(rows));
  }
  return out;
}

// 3 top-level centres, 3 sub-centres 20 bits from each: 9 clusters in a two-level hierarchy.
std::vector<cv::Mat> hierarchicalCentres(std::mt19937& rng) {
  std::vector<cv::Mat> subs;
  for (int t = 0; t < 3; ++t) {
    const cv::Mat top = randomDescriptor(rng);
    for (int s = 0; s < 3; ++s) subs.push_back(flipped(top, 20, rng));
  }
  return subs;
}

// Every noisy sample of cluster c gets one word, different from every other cluster's.
void expectClustersRecovered(const Vocabulary& v, const std::vector<cv::Mat>& centres, int bits, std::mt19937& rng) {
  std::set<WordId> used;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const WordId w = v.word(centres[c]);
    for (int s = 0; s < 20; ++s) EXPECT_EQ(v.word(flipped(centres[c], bits, rng)), w) << "cluster " << c;
    EXPECT_TRUE(used.insert(w).second) << "cluster " << c << " shares word " << w;
  }
}

std::string tempPath(const std::string& name) {
  return (fs::path(testing::TempDir()) / ("slam_place_" + name)).string();
}

std::vector<char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string loadError(const std::string& path) {
  auto r = Vocabulary::load(path);
  return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : std::string("loaded");
}

BowVector bowOf(std::initializer_list<WordId> words) {
  BowVector b;
  for (WordId w : words) b.words.emplace_back(w, 1.0F / static_cast<float>(words.size()));
  return b;
}

TEST(Vocabulary, EmptyHasNoWordsAndTransformsToNothing) {
  const Vocabulary v;
  EXPECT_EQ(v.words(), 0);
  std::mt19937 rng(1);
  BowVector bow{{{1, 1.0F}}};
  FeatureVector fv{{{1, 1}}};
  v.transform(randomDescriptor(rng), bow, &fv);
  EXPECT_TRUE(bow.words.empty());
  EXPECT_TRUE(fv.entries.empty());
  EXPECT_EQ(v.word(randomDescriptor(rng)), 0U);
}

TEST(Vocabulary, TrainRejectsBadArguments) {
  std::mt19937 rng(1);
  const std::vector<cv::Mat> images{randomDescriptor(rng)};
  EXPECT_THROW(Vocabulary::train(images, 1, 2), std::invalid_argument);
  EXPECT_THROW(Vocabulary::train(images, Vocabulary::kMaxK + 1, 2), std::invalid_argument);
  EXPECT_THROW(Vocabulary::train(images, 10, 0), std::invalid_argument);
  EXPECT_THROW(Vocabulary::train({cv::Mat()}, 10, 2), std::invalid_argument);
  EXPECT_THROW(Vocabulary::train({cv::Mat(3, 16, CV_8UC1)}, 10, 2), std::invalid_argument);
}

TEST(Vocabulary, FlatTrainingRecoversClusters) {
  std::mt19937 rng(7);
  std::vector<cv::Mat> centres;
  for (int c = 0; c < 10; ++c) centres.push_back(randomDescriptor(rng));
  const Vocabulary v = Vocabulary::train(clusteredImages(centres, 5, 4, 4, rng), 10, 1);
  EXPECT_EQ(v.words(), 10);
  EXPECT_EQ(v.k(), 10);
  EXPECT_EQ(v.levels(), 1);
  expectClustersRecovered(v, centres, 4, rng);
}

TEST(Vocabulary, HierarchicalTrainingRecoversClusters) {
  std::mt19937 rng(11);
  const std::vector<cv::Mat> centres = hierarchicalCentres(rng);
  const std::vector<cv::Mat> images = clusteredImages(centres, 4, 6, 3, rng);
  for (std::uint32_t seed : {1U, 2U, 3U}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Vocabulary v = Vocabulary::train(images, 3, 2, seed);
    EXPECT_EQ(v.words(), 9);
    expectClustersRecovered(v, centres, 3, rng);
  }
}

TEST(Vocabulary, TrainingIsDeterministicForASeed) {
  std::mt19937 rng(3);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 4; ++i) {
    std::vector<cv::Mat> rows;
    for (int r = 0; r < 300; ++r) rows.push_back(randomDescriptor(rng));
    images.push_back(stack(rows));
  }
  const std::string a = tempPath("det_a.bin"), b = tempPath("det_b.bin");
  ASSERT_EQ(Vocabulary::train(images, 5, 3, 42).save(a), "");
  ASSERT_EQ(Vocabulary::train(images, 5, 3, 42).save(b), "");
  EXPECT_EQ(readBytes(a), readBytes(b));
}

TEST(Vocabulary, IdfWeightsAndL1Normalisation) {
  // Cluster c appears in the images of `in[c]` (of 4): idf = log(4 / |in[c]|).
  std::mt19937 rng(5);
  const std::vector<std::vector<int>> in{{0}, {0, 1}, {0, 1, 2, 3}, {1, 2, 3}, {2, 3}, {3}};
  std::vector<cv::Mat> centres;
  for (std::size_t c = 0; c < in.size(); ++c) centres.push_back(randomDescriptor(rng));
  std::vector<std::vector<cv::Mat>> rows(4);
  for (std::size_t c = 0; c < in.size(); ++c) {
    for (int i : in[c]) {
      for (int s = 0; s < 5; ++s) rows[static_cast<std::size_t>(i)].push_back(flipped(centres[c], 3, rng));
    }
  }
  std::vector<cv::Mat> images;
  for (const auto& r : rows) images.push_back(stack(r));
  const Vocabulary v = Vocabulary::train(images, 6, 1);
  ASSERT_EQ(v.words(), 6);

  // One sample of cluster 0 (idf log 4), one of cluster 1 (log 2), three of cluster 2 (idf 0: left out).
  const cv::Mat query = stack({flipped(centres[0], 2, rng), flipped(centres[1], 2, rng), flipped(centres[2], 2, rng),
                               flipped(centres[2], 2, rng), flipped(centres[2], 2, rng)});
  BowVector bow;
  v.transform(query, bow);
  ASSERT_EQ(bow.words.size(), 2U);
  std::map<WordId, float> weight(bow.words.begin(), bow.words.end());
  EXPECT_NEAR(weight[v.word(centres[0])], 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(weight[v.word(centres[1])], 1.0 / 3.0, 1e-6);
  EXPECT_LT(bow.words[0].first, bow.words[1].first);

  // Random descriptors: strictly sorted, positive, summing to 1.
  std::vector<cv::Mat> many;
  for (int i = 0; i < 200; ++i) many.push_back(flipped(centres[static_cast<std::size_t>(i) % 6], 20, rng));
  v.transform(stack(many), bow);
  double sum = 0;
  for (std::size_t i = 0; i < bow.words.size(); ++i) {
    EXPECT_GT(bow.words[i].second, 0.0F);
    if (i > 0) {
      EXPECT_LT(bow.words[i - 1].first, bow.words[i].first);
    }
    sum += static_cast<double>(bow.words[i].second);
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
}

TEST(Vocabulary, FeatureVectorGroupsKeypointsByNode) {
  std::mt19937 rng(11);
  const std::vector<cv::Mat> centres = hierarchicalCentres(rng);
  const Vocabulary v = Vocabulary::train(clusteredImages(centres, 4, 6, 3, rng), 3, 2);
  std::vector<cv::Mat> rows;
  for (int r = 0; r < 27; ++r) rows.push_back(flipped(centres[static_cast<std::size_t>(r) % 9], 3, rng));
  const cv::Mat d = stack(rows);
  BowVector bow;
  FeatureVector fv;
  for (int up : {0, 1, 2, 5}) {
    SCOPED_TRACE("levelsUp " + std::to_string(up));
    v.transform(d, bow, &fv, up);
    ASSERT_EQ(fv.entries.size(), 27U);
    EXPECT_TRUE(std::is_sorted(fv.entries.begin(), fv.entries.end()));
    std::vector<std::uint32_t> node(27);
    for (const auto& [n, kp] : fv.entries) node[static_cast<std::size_t>(kp)] = n;
    for (int a = 0; a < 27; ++a) {
      for (int b = 0; b < 27; ++b) {
        // Same node iff same cluster (leaves), same top-level group (one up), always (two or more up).
        const bool same = up == 0 ? a % 9 == b % 9 : up == 1 ? a % 9 / 3 == b % 9 / 3 : true;
        EXPECT_EQ(node[static_cast<std::size_t>(a)] == node[static_cast<std::size_t>(b)], same) << a << " " << b;
      }
    }
    if (up >= 2) {
      EXPECT_EQ(node[0], 0U);  // the root
    }
  }
  // word() agrees with transform's leaves: same word iff same leaf.
  v.transform(d, bow, &fv, 0);
  std::vector<std::uint32_t> leaf(27);
  for (const auto& [n, kp] : fv.entries) leaf[static_cast<std::size_t>(kp)] = n;
  for (int a = 0; a < 27; ++a) {
    for (int b = 0; b < 27; ++b) {
      EXPECT_EQ(v.word(d.row(a)) == v.word(d.row(b)),
                leaf[static_cast<std::size_t>(a)] == leaf[static_cast<std::size_t>(b)]);
    }
  }
}

TEST(Vocabulary, ScoreIsOneForEqualZeroForDisjoint) {
  const BowVector a = bowOf({1, 2, 3, 4}), b = bowOf({5, 6}), c = bowOf({3, 4, 5, 6});
  EXPECT_NEAR(Vocabulary::score(a, a), 1.0, 1e-6);
  EXPECT_EQ(Vocabulary::score(a, b), 0.0);
  EXPECT_NEAR(Vocabulary::score(a, c), 0.5, 1e-6);  // 1 - 0.5 * (4 * 0.25 + 2 * 0.25 ... ) = sum of min
  EXPECT_EQ(Vocabulary::score(a, c), Vocabulary::score(c, a));
  EXPECT_EQ(Vocabulary::score(a, BowVector{}), 0.0);
  // Against the definition 1 - 0.5 |a - b|_1 on unequal weights.
  const BowVector x{{{1, 0.5F}, {2, 0.3F}, {4, 0.2F}}}, y{{{2, 0.6F}, {3, 0.1F}, {4, 0.3F}}};
  const double l1 = 0.5 + std::abs(0.3 - 0.6) + 0.1 + std::abs(0.2 - 0.3);
  EXPECT_NEAR(Vocabulary::score(x, y), 1 - 0.5 * l1, 1e-6);
}

TEST(Vocabulary, SaveLoadRoundTripTransformsAlike) {
  std::mt19937 rng(9);
  std::vector<cv::Mat> centres;
  for (int c = 0; c < 40; ++c) centres.push_back(randomDescriptor(rng));
  const Vocabulary v = Vocabulary::train(clusteredImages(centres, 6, 8, 30, rng, true), 4, 3);
  const std::string path = tempPath("roundtrip.bin");
  ASSERT_EQ(v.save(path), "");
  EXPECT_FALSE(fs::exists(path + ".part"));
  auto loaded = Vocabulary::load(path);
  ASSERT_TRUE(std::holds_alternative<Vocabulary>(loaded)) << std::get<std::string>(loaded);
  const Vocabulary& w = std::get<Vocabulary>(loaded);
  EXPECT_EQ(w.words(), v.words());
  EXPECT_EQ(w.k(), 4);
  EXPECT_EQ(w.levels(), 3);
  std::vector<cv::Mat> rows;
  for (int r = 0; r < 500; ++r) {
    rows.push_back(r % 2 == 0 ? randomDescriptor(rng) : flipped(centres[static_cast<std::size_t>(r) % 40], 30, rng));
  }
  const cv::Mat d = stack(rows);
  for (int up : {0, 1, 2}) {
    BowVector a, b;
    FeatureVector fa, fb;
    v.transform(d, a, &fa, up);
    w.transform(d, b, &fb, up);
    EXPECT_GT(a.words.size(), 10U);
    EXPECT_EQ(a.words, b.words);
    EXPECT_EQ(fa.entries, fb.entries);
  }
  const std::string again = tempPath("roundtrip2.bin");
  ASSERT_EQ(w.save(again), "");
  EXPECT_EQ(readBytes(path), readBytes(again));
}

TEST(Vocabulary, LoadNamesTheFileAndWhatIsWrong) {
  std::mt19937 rng(2);
  std::vector<cv::Mat> rows;
  for (int r = 0; r < 200; ++r) rows.push_back(randomDescriptor(rng));
  const std::string good = tempPath("good.bin");
  ASSERT_EQ(Vocabulary::train({stack(rows)}, 4, 2).save(good), "");
  const std::vector<char> bytes = readBytes(good);
  ASSERT_GT(bytes.size(), 100U);

  const std::string missing = tempPath("missing.bin");
  fs::remove(missing);
  EXPECT_EQ(loadError(missing), missing + ": not found");

  const std::string truncated = tempPath("truncated.bin");
  writeBytes(truncated,
             std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)));
  EXPECT_EQ(loadError(truncated).rfind(truncated + ": truncated", 0), 0U) << loadError(truncated);
  writeBytes(truncated, std::vector<char>(bytes.begin(), bytes.begin() + 12));
  EXPECT_EQ(loadError(truncated).rfind(truncated + ": truncated", 0), 0U) << loadError(truncated);

  const std::string garbage = tempPath("garbage.bin");
  std::vector<char> noise(1000);
  for (char& c : noise) c = static_cast<char>(rng() & 0xFFU);
  writeBytes(garbage, noise);
  EXPECT_EQ(loadError(garbage).rfind(garbage + ": bad magic", 0), 0U) << loadError(garbage);

  const std::string longer = tempPath("longer.bin");
  std::vector<char> extra = bytes;
  extra.push_back('x');
  writeBytes(longer, extra);
  EXPECT_EQ(loadError(longer).rfind(longer + ": inconsistent sizes", 0), 0U) << loadError(longer);

  const std::string header = tempPath("header.bin");
  std::vector<char> badCount = bytes;
  badCount[12] = 1;  // k = 1
  writeBytes(header, badCount);
  EXPECT_EQ(loadError(header).rfind(header + ": inconsistent sizes", 0), 0U) << loadError(header);

  const std::string corrupted = tempPath("corrupted.bin");
  std::vector<char> flippedByte = bytes;
  flippedByte[bytes.size() / 2] = static_cast<char>(flippedByte[bytes.size() / 2] ^ 0x10);
  writeBytes(corrupted, flippedByte);
  EXPECT_EQ(loadError(corrupted).rfind(corrupted + ": checksum mismatch", 0), 0U) << loadError(corrupted);

  EXPECT_EQ(loadError(good), "loaded");
  // save into a folder that does not exist: an error, nothing written.
  const std::string nowhere = tempPath("no-such-dir/vocab.bin");
  EXPECT_NE(std::get<Vocabulary>(Vocabulary::load(good)).save(nowhere), "");
  EXPECT_FALSE(fs::exists(nowhere));
  EXPECT_NE(Vocabulary().save(tempPath("empty.bin")), "");
}

TEST(Vocabulary, TransformAllocatesNothingOnceWarm) {
  std::mt19937 rng(4);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 5; ++i) {
    std::vector<cv::Mat> rows;
    for (int r = 0; r < 1000; ++r) rows.push_back(randomDescriptor(rng));
    images.push_back(stack(rows));
  }
  const Vocabulary v = Vocabulary::train(images, 10, 3);
  BowVector bow;
  FeatureVector fv;
  v.transform(images[0], bow, &fv);
  for (int i = 1; i < 5; ++i) {
    const test::AllocationScope scope;
    v.transform(images[static_cast<std::size_t>(i)], bow, &fv);
    (void)v.word(images[static_cast<std::size_t>(i)].row(0));
    EXPECT_EQ(scope.count(), 0U) << "image " << i;
    EXPECT_EQ(fv.entries.size(), 1000U);
  }
}

TEST(KeyFrameDatabase, QueryCountsCommonWordsAndExcludes) {
  KeyFrameDatabase db;
  db.add(0, bowOf({1, 2, 3}));
  db.add(1, bowOf({2, 3, 4, 5}));
  db.add(2, bowOf({7}));
  db.add(5, bowOf({1, 5}));
  EXPECT_EQ(db.size(), 4U);
  ASSERT_NE(db.bow(1), nullptr);
  EXPECT_EQ(db.bow(1)->words, bowOf({2, 3, 4, 5}).words);
  EXPECT_EQ(db.bow(3), nullptr);
  EXPECT_EQ(db.bow(-1), nullptr);
  EXPECT_EQ(db.bow(100), nullptr);

  const BowVector q = bowOf({2, 3, 5});
  std::vector<KeyFrameDatabase::Candidate> out;
  std::vector<int> asked;
  db.query(
      q,
      [&](int kf) {
        asked.push_back(kf);
        return false;
      },
      out);
  std::map<int, KeyFrameDatabase::Candidate> byKf;
  for (const auto& c : out) byKf.emplace(c.keyframe, c);
  ASSERT_EQ(byKf.size(), 3U);
  EXPECT_EQ(byKf.at(0).commonWords, 2);
  EXPECT_EQ(byKf.at(1).commonWords, 3);
  EXPECT_EQ(byKf.at(5).commonWords, 1);
  for (const auto& [kf, c] : byKf) EXPECT_DOUBLE_EQ(c.score, Vocabulary::score(q, *db.bow(kf))) << kf;
  std::sort(asked.begin(), asked.end());
  EXPECT_EQ(asked, (std::vector<int>{0, 1, 5}));  // once per keyframe met

  db.query(
      q, [](int kf) { return kf == 1; }, out);
  ASSERT_EQ(out.size(), 2U);
  for (const auto& c : out) EXPECT_NE(c.keyframe, 1);
  db.query(bowOf({9}), {}, out);
  EXPECT_TRUE(out.empty());
  // Keyframe 1 shares 3 words, 0 shares 2, 5 shares 1: above 0.5 x 3 only 1 and 0 stay.
  db.query(q, {}, out, 0.5);
  byKf.clear();
  for (const auto& c : out) byKf.emplace(c.keyframe, c);
  ASSERT_EQ(byKf.size(), 2U);
  EXPECT_EQ(byKf.count(5), 0U);
  EXPECT_DOUBLE_EQ(byKf.at(0).score, Vocabulary::score(q, *db.bow(0)));
}

TEST(KeyFrameDatabase, EraseAndReplace) {
  KeyFrameDatabase db;
  db.add(0, bowOf({1, 2, 3}));
  db.add(1, bowOf({2, 3, 4, 5}));
  db.add(2, bowOf({7}));
  std::vector<KeyFrameDatabase::Candidate> out;
  db.erase(1);
  db.erase(1);  // twice: no-op
  db.erase(42);
  EXPECT_EQ(db.size(), 2U);
  EXPECT_EQ(db.bow(1), nullptr);
  db.query(bowOf({2, 3, 4, 5}), {}, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].keyframe, 0);
  EXPECT_EQ(out[0].commonWords, 2);

  db.add(0, bowOf({7}));  // replaces keyframe 0's words
  EXPECT_EQ(db.size(), 2U);
  db.query(bowOf({2, 3, 4, 5}), {}, out);
  EXPECT_TRUE(out.empty());
  db.query(bowOf({7}), {}, out);
  ASSERT_EQ(out.size(), 2U);
  for (const auto& c : out) EXPECT_NEAR(c.score, 1.0, 1e-6);
  db.add(0, *db.bow(0));  // its own words again
  ASSERT_NE(db.bow(0), nullptr);
  EXPECT_EQ(db.bow(0)->words.size(), 1U);
}

// The shipped vocabulary, and real images it was not trained on.
TEST(ShippedVocabulary, NearbyFramesScoreHigherThanDistantOnes) {
  const std::string path = EXPLORB_SOURCE_DIR "/firmware_app/slam/place/orb-vocabulary.bin";
  EXPECT_EQ(std::string(defaultVocabularyFile()), path);
  auto loaded = Vocabulary::load(path);
  ASSERT_TRUE(std::holds_alternative<Vocabulary>(loaded)) << std::get<std::string>(loaded);
  const Vocabulary& v = std::get<Vocabulary>(loaded);
  EXPECT_EQ(v.k(), 10);
  EXPECT_EQ(v.levels(), 4);
  EXPECT_GT(v.words(), 5000);

  const std::string data = EXPLORB_SOURCE_DIR "/../shared/data/rgbd/7scenes-50/rgb/";
  if (!fs::exists(data)) GTEST_SKIP() << data << " not found";
  // Frames 0 and 2 (1/15 s apart: 8 mm, 1.5 degrees) and frame 49 (1.6 s later: 0.21 m, 32 degrees).
  OrbExtractor orb(OrbOptions{}, 640, 480);
  std::vector<BowVector> bows;
  cv::Mat descriptors;
  for (const char* name : {"6.000000.png", "6.066667.png", "7.633333.png"}) {
    const cv::Mat gray = cv::imread(data + name, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << data << name;
    std::vector<cv::KeyPoint> kps;
    orb.extract(gray, kps, descriptors);
    bows.emplace_back();
    v.transform(descriptors, bows.back());
  }
  const double nearby = Vocabulary::score(bows[0], bows[1]), distant = Vocabulary::score(bows[0], bows[2]);
  std::printf("[ scores   ] nearby %.3f, distant %.3f (%zu, %zu, %zu words)\n", nearby, distant, bows[0].words.size(),
              bows[1].words.size(), bows[2].words.size());
  EXPECT_GT(nearby, distant);

  // The cost of a frame (the last image's descriptors) in the tracking task.
  BowVector bow;
  FeatureVector fv;
  constexpr int kRuns = 200;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRuns; ++i) v.transform(descriptors, bow, &fv);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / kRuns;
  std::printf("[ timing   ] transform of %d descriptors: %.1f us (%.1f us per 1000)\n", descriptors.rows, us,
              us * 1000.0 / std::max(1, descriptors.rows));
}

}  // namespace
}  // namespace explorb::slam
