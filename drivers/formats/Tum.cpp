#include "drivers/formats/Tum.hpp"

#include "drivers/formats/AtomicFile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace explorb::formats::tum {

using formats::writeFileAtomically;
namespace {

namespace fs = std::filesystem;

// Calls fn(fields, lineNumber) for every non-comment, non-blank line; an error text or empty.
template <typename Fn>
std::string forEachLine(const fs::path& file, Fn&& fn) {
  std::ifstream in(file);
  if (!in) return file.string() + ": cannot open";
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream is(line);
    std::vector<std::string> fields;
    for (std::string f; is >> f;) fields.push_back(f);
    if (fields.empty()) continue;
    if (std::string e = fn(fields, n); !e.empty()) return file.string() + ":" + std::to_string(n) + ": " + e;
  }
  return {};
}

bool number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v);
}

struct Stamped {
  double t;
  std::string path;
};

std::variant<std::vector<Stamped>, std::string> readList(const fs::path& file) {
  std::vector<Stamped> out;
  const std::string e = forEachLine(file, [&](const std::vector<std::string>& f, int) -> std::string {
    double t = 0;
    if (f.size() != 2 || !number(f[0], t)) return "expected \"timestamp filename\"";
    out.push_back({t, (file.parent_path() / f[1]).string()});
    return {};
  });
  if (!e.empty()) return e;
  return out;
}

std::optional<Intrinsics> readIntrinsics(const fs::path& file, std::string& error) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  double k[9];
  for (double& v : k) {
    if (!(in >> v) || !std::isfinite(v)) {
      error = file.string() + ": expected a 3x3 matrix (fx 0 cx / 0 fy cy / 0 0 1)";
      return std::nullopt;
    }
  }
  if (k[0] <= 0 || k[4] <= 0) {
    error = file.string() + ": fx and fy must be positive";
    return std::nullopt;
  }
  return Intrinsics{k[0], k[4], k[2], k[5]};
}

}  // namespace

std::variant<Dataset, std::string> loadDataset(const std::string& dir, double maxDifference) {
  Dataset d;
  d.dir = dir;
  const fs::path root(dir);
  if (!fs::is_directory(root)) return dir + ": not a folder (expected a TUM RGB-D dataset folder)";
  if (fs::exists(root / "associations.txt")) {
    const std::string e =
        forEachLine(root / "associations.txt", [&](const std::vector<std::string>& f, int) -> std::string {
          Frame fr;
          if (f.size() != 4 || !number(f[0], fr.rgbStamp) || !number(f[2], fr.depthStamp)) {
            return "expected \"rgb_timestamp rgb_file depth_timestamp depth_file\"";
          }
          fr.rgbPath = (root / f[1]).string();
          fr.depthPath = (root / f[3]).string();
          d.frames.push_back(std::move(fr));
          return {};
        });
    if (!e.empty()) return e;
  } else {
    auto rgb = readList(root / "rgb.txt");
    if (auto* e = std::get_if<std::string>(&rgb)) return *e + " (and no associations.txt)";
    auto depth = readList(root / "depth.txt");
    if (auto* e = std::get_if<std::string>(&depth)) return *e + " (and no associations.txt)";
    const auto& r = std::get<0>(rgb);
    const auto& dep = std::get<0>(depth);
    std::vector<bool> used(dep.size(), false);
    for (const Stamped& c : r) {  // nearest unused depth image within maxDifference
      std::size_t best = dep.size();
      for (std::size_t i = 0; i < dep.size(); ++i) {
        if (!used[i] && std::fabs(dep[i].t - c.t) <= maxDifference &&
            (best == dep.size() || std::fabs(dep[i].t - c.t) < std::fabs(dep[best].t - c.t))) {
          best = i;
        }
      }
      if (best == dep.size()) continue;
      used[best] = true;
      d.frames.push_back({c.t, dep[best].t, c.path, dep[best].path});
    }
  }
  std::stable_sort(d.frames.begin(), d.frames.end(),
                   [](const Frame& a, const Frame& b) { return a.rgbStamp < b.rgbStamp; });
  if (d.frames.empty()) return dir + ": no colour/depth pairs";
  std::string error;
  d.intrinsics = readIntrinsics(root / "camera-intrinsics.txt", error);
  if (!error.empty()) return error;
  return d;
}

std::variant<std::vector<StampedPose>, std::string> readTrajectory(const std::string& path) {
  std::vector<StampedPose> out;
  const std::string e = forEachLine(path, [&](const std::vector<std::string>& f, int) -> std::string {
    double v[8];
    if (f.size() != 8) return "expected \"timestamp tx ty tz qx qy qz qw\"";
    for (int i = 0; i < 8; ++i) {
      if (!number(f[static_cast<std::size_t>(i)], v[i]))
        return "not a number: '" + f[static_cast<std::size_t>(i)] + "'";
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::fabs(q.norm() - 1) > 1e-3) return "the quaternion is not unit length";
    StampedPose p;
    p.stamp = v[0];
    p.pose.linear() = q.normalized().toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    out.push_back(p);
    return {};
  });
  if (!e.empty()) return e;
  if (out.empty()) return path + ": no poses";
  return out;
}

std::string writeTrajectory(const std::string& path, const std::vector<StampedPose>& poses, const char* what) {
  std::string text = std::string("# timestamp tx ty tz qx qy qz qw (") + what + ")\n";
  char line[160];
  for (const StampedPose& p : poses) {
    const Eigen::Quaterniond q(p.pose.linear());
    const Eigen::Vector3d t = p.pose.translation();
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.7f %.7f %.7f %.7f\n", p.stamp, t.x(), t.y(), t.z(), q.x(),
                  q.y(), q.z(), q.w());
    text += line;
  }
  return writeFileAtomically(path, text);
}

}  // namespace explorb::formats::tum
