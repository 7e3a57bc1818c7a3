// explorb-vocab-train: trains the place-recognition vocabulary (Vocabulary::train) on the ORB
// descriptors of TUM RGB-D folders, extracted exactly as the SLAM extracts them (the robot's
// slam.orb settings at the folder's image size, buildFrame), so that the words match the onboard
// descriptors.
//   explorb-vocab-train --out FILE [--k 10] [--levels 4] [--every 10] [--seed 1] [--config FILE] DIR [DIR ...]
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/formats/CommandLine.hpp"
#include "firmware_app/config/ConfigLoader.hpp"
#include "firmware_app/slam/frame/Frame.hpp"
#include "drivers/formats/Tum.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"

namespace {

using namespace explorb::slam;
namespace tum = explorb::formats::tum;

const char* kUsage =
    "usage: explorb-vocab-train --out FILE [--k K] [--levels L] [--every N] [--seed S] [--config FILE] DIR [DIR ...]\n"
    "  Trains a k-majority vocabulary tree (K children per node, default 10; L levels, default 4;\n"
    "  about K^L words) on the ORB descriptors of every N-th frame (default 10) of each TUM RGB-D\n"
    "  folder DIR (rgb.txt + depth.txt or associations.txt), k-means++ seeded with S (default 1),\n"
    "  and writes it to FILE (through FILE.part: complete or absent). The descriptors are extracted\n"
    "  with the slam.orb.* settings of the robot's configuration FILE (default: the robot's defaults).\n"
    "Exit codes: 0 ok, 1 a file could not be read or written (nothing written), 2 bad command line.\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-vocab-train: %s\n%s", why.c_str(), kUsage);
  return 2;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "explorb-vocab-train: %s\n", why.c_str());
  return 1;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The descriptors of every `every`-th frame of the folder, appended to `images`; an error or "".
std::string extract(const std::string& dir, int every, const OrbOptions& options, std::vector<cv::Mat>& images) {
  auto loaded = tum::loadDataset(dir);
  if (auto* e = std::get_if<std::string>(&loaded)) return *e;
  const tum::Dataset& ds = std::get<tum::Dataset>(loaded);
  std::unique_ptr<OrbExtractor> orb;
  Frame frame;
  for (std::size_t i = 0; i < ds.frames.size(); i += static_cast<std::size_t>(every)) {
    const tum::Frame& fr = ds.frames[i];
    const cv::Mat gray = cv::imread(fr.rgbPath, cv::IMREAD_GRAYSCALE);
    const cv::Mat depth = cv::imread(fr.depthPath, cv::IMREAD_UNCHANGED);
    if (gray.empty() || depth.empty() || depth.type() != CV_16UC1 || depth.size() != gray.size()) {
      return fr.rgbPath + " / " + fr.depthPath +
             ": cannot read (expected 8-bit colour and 16-bit depth of the same size)";
    }
    if (!orb || gray.cols != frame.width || gray.rows != frame.height) {
      try {
        orb = std::make_unique<OrbExtractor>(options, gray.cols, gray.rows);
      } catch (const std::invalid_argument& e) {
        return fr.rgbPath + ": " + e.what();
      }
    }
    buildFrame(*orb, gray, depth, ds.depthFactor, fr.rgbStamp, frame);
    images.push_back(frame.descriptors.clone());
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = explorb::formats::cli;
  const std::vector<std::string> a(argv + 1, argv + argc);
  if (!a.empty() && (a[0] == "--help" || a[0] == "-h")) {  // first only: elsewhere a bad argument
    std::printf("%s", kUsage);
    return 0;
  }
  std::string out;
  long long k = 10, levels = 4, every = 10, seed = 1;
  std::vector<std::string> dirs;
  explorb::app::Options robot;  // --config's slam.orb
  cli::Parser p;
  // An unknown option and an option without its value, in the same words.
  auto bad = [](const std::string& arg) { return "bad or incomplete argument '" + arg + "'"; };
  auto integerOption = [&](const std::string& name, long long& target, long long lo, long long hi, std::string why) {
    p.option(name, 1, bad(name), [&target, lo, hi, why](const cli::Values& v) -> std::string {
      const std::optional<long long> n = cli::integer(v[0], lo, hi);
      if (!n) return why;
      target = *n;
      return "";
    });
  };
  p.text("--out", out, bad("--out"));
  integerOption("--k", k, 2, Vocabulary::kMaxK,
                "--k expects an integer in [2, " + std::to_string(Vocabulary::kMaxK) + "]");
  integerOption("--levels", levels, 1, Vocabulary::kMaxLevels,
                "--levels expects an integer in [1, " + std::to_string(Vocabulary::kMaxLevels) + "]");
  integerOption("--every", every, 1, 1000000, "--every expects a positive integer");
  integerOption("--seed", seed, 0, 0xFFFFFFFFLL, "--seed expects an integer in [0, 2^32)");
  p.option("--config", 1, bad("--config"), [&robot](const cli::Values& v) -> std::string {
    auto loaded = explorb::app::loadConfigFile(v[0]);
    if (auto* e = std::get_if<explorb::app::ConfigError>(&loaded)) return e->message;
    robot = std::get<explorb::app::Options>(loaded);
    return "";
  });
  const std::string error = p.parse(a, [&](const std::string& arg) {
    if (arg.rfind("--", 0) == 0) return bad(arg);
    dirs.push_back(arg);
    return std::string();
  });
  if (!error.empty()) return usage(error);
  if (out.empty()) return usage("--out FILE is required");
  if (dirs.empty()) return usage("give at least one TUM RGB-D folder");

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<cv::Mat> images;
  for (const std::string& dir : dirs) {
    const std::size_t before = images.size();
    if (const std::string e = extract(dir, static_cast<int>(every), robot.slam.orb, images); !e.empty()) return fail(e);
    std::printf("%s: %zu images\n", dir.c_str(), images.size() - before);
  }
  std::size_t descriptors = 0;
  for (const cv::Mat& d : images) descriptors += static_cast<std::size_t>(d.rows);
  if (descriptors == 0) return fail("no ORB descriptors in the given folders");
  const double extractS = secondsSince(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const Vocabulary vocabulary =
      Vocabulary::train(images, static_cast<int>(k), static_cast<int>(levels), static_cast<std::uint32_t>(seed));
  const double trainS = secondsSince(t1);
  if (const std::string e = vocabulary.save(out); !e.empty()) return fail(e);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(out, ec);
  std::printf("%zu images, %zu descriptors, k %lld, levels %lld, seed %lld: %d words\n", images.size(), descriptors, k,
              levels, seed, vocabulary.words());
  std::printf("time: extraction %.1f s, training %.1f s\n", extractS, trainS);
  std::printf("vocabulary: %s (%llu bytes)\n", out.c_str(), static_cast<unsigned long long>(ec ? 0 : bytes));
  return 0;
}
