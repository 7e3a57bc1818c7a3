#include "sim_bridge/simulator/world/Textures.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <fstream>
#include <string_view>
#include <vector>

#include "sim_bridge/simulator/world/PathResolve.hpp"

namespace explorb::sim::detail {

namespace {

// The PNG without its iCCP chunks (colour profiles, which OpenCV ignores anyway): many AWS
// textures carry a profile libpng calls "known incorrect" and warns about on stderr, and the
// library must print nothing. Anything that is not a well-formed PNG is returned unchanged.
std::vector<std::uint8_t> withoutIccp(std::vector<std::uint8_t> bytes) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin())) return bytes;
  std::vector<std::uint8_t> out(bytes.begin(), bytes.begin() + 8);
  std::size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const std::size_t length = (std::size_t{bytes[at]} << 24) | (std::size_t{bytes[at + 1]} << 16) |
                               (std::size_t{bytes[at + 2]} << 8) | std::size_t{bytes[at + 3]};
    if (length > bytes.size() - at - 12) return bytes;  // truncated: let the decoder complain
    const std::string_view type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
    if (type != "iCCP")
      out.insert(out.end(), bytes.begin() + static_cast<std::ptrdiff_t>(at),
                 bytes.begin() + static_cast<std::ptrdiff_t>(at + 12 + length));
    at += 12 + length;
    if (type == "IEND") return out;
  }
  return bytes;
}

}  // namespace

cv::Mat loadTextureRgb(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : 0;
  if (size <= 0) return {};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) return {};
  try {  // a corrupt file can make a decoder throw: it is then a texture that cannot be decoded
    cv::Mat bgr = cv::imdecode(withoutIccp(std::move(bytes)), cv::IMREAD_COLOR);  // 8-bit BGR, alpha dropped
    if (bgr.empty() || bgr.type() != CV_8UC3) return {};
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
  } catch (const cv::Exception&) {
    return {};
  }
}

namespace {

cv::Vec3b randomColour(Rng& rng, int lo, int hi) {
  return {static_cast<std::uint8_t>(rng.uniformInt(lo, hi)), static_cast<std::uint8_t>(rng.uniformInt(lo, hi)),
          static_cast<std::uint8_t>(rng.uniformInt(lo, hi))};
}

cv::Scalar scalarOf(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

// Adds uniform noise in [-amplitude, amplitude] to every channel of every pixel.
// (One RNG draw gives eight bytes of noise.)
void addNoise(cv::Mat& img, Rng& rng, int amplitude) {
  const int span = 2 * amplitude + 1;
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<std::uint8_t>(y);
    std::uint64_t bits = 0;
    for (int x = 0; x < img.cols * 3; ++x) {
      if (x % 8 == 0) bits = rng.next();
      const int v = row[x] + static_cast<int>(bits & 0xFFU) % span - amplitude;
      bits >>= 8;
      row[x] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }
}

}  // namespace

cv::Mat substituteTexture(std::string_view name, int size) {
  Rng rng(hashName(name));
  const cv::Vec3b a = randomColour(rng, 30, 110);
  const cv::Vec3b b = randomColour(rng, 150, 240);
  const int cells = 8;
  const int phase = rng.uniformInt(0, 1);
  cv::Mat img(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < size; ++x) {
      row[x] = (((x * cells / size) + (y * cells / size) + phase) % 2 == 0) ? a : b;
    }
  }
  addNoise(img, rng, 12);
  return img;
}

cv::Mat featureTexture(Rng& rng, int cols, int rows, const cv::Vec3b& base, int shapes) {
  cv::Mat img(rows, cols, CV_8UC3, scalarOf(base));
  const int minSide = std::min(cols, rows);
  for (int i = 0; i < shapes; ++i) {
    const bool dark = rng.uniform() < 0.5;
    const cv::Scalar colour = scalarOf(dark ? randomColour(rng, 0, 70) : randomColour(rng, 180, 255));
    const cv::Point c(rng.uniformInt(0, cols - 1), rng.uniformInt(0, rows - 1));
    const int s = rng.uniformInt(minSide / 40 + 2, minSide / 6 + 3);
    switch (rng.uniformInt(0, 3)) {
      case 0:
        cv::rectangle(img, c, c + cv::Point(s, rng.uniformInt(s / 3 + 1, s)), colour, cv::FILLED, cv::LINE_8);
        break;
      case 1:
        cv::circle(img, c, s / 2 + 1, colour, cv::FILLED, cv::LINE_8);
        break;
      case 2:
        cv::line(img, c, c + cv::Point(rng.uniformInt(-2 * s, 2 * s), rng.uniformInt(-2 * s, 2 * s)), colour,
                 rng.uniformInt(2, 6), cv::LINE_8);
        break;
      default: {  // a small triangle
        const cv::Point pts[3] = {c, c + cv::Point(s, rng.uniformInt(0, s)), c + cv::Point(rng.uniformInt(0, s), s)};
        cv::fillConvexPoly(img, pts, 3, colour, cv::LINE_8);
        break;
      }
    }
  }
  addNoise(img, rng, 10);
  return img;
}

cv::Mat floorTexture(Rng& rng, int cols, int rows) {
  cv::Mat img(rows, cols, CV_8UC3);
  const int plankH = std::max(8, rows / 40);
  for (int y0 = 0; y0 < rows; y0 += plankH) {
    int x0 = -rng.uniformInt(0, cols / 8);
    while (x0 < cols) {
      const int len = rng.uniformInt(cols / 12, cols / 5);
      const cv::Vec3b wood(static_cast<std::uint8_t>(rng.uniformInt(120, 200)),
                           static_cast<std::uint8_t>(rng.uniformInt(80, 130)),
                           static_cast<std::uint8_t>(rng.uniformInt(40, 80)));
      cv::rectangle(img, cv::Point(x0, y0), cv::Point(x0 + len - 1, y0 + plankH - 2), scalarOf(wood), cv::FILLED,
                    cv::LINE_8);
      cv::line(img, cv::Point(x0, y0), cv::Point(x0, y0 + plankH - 1), cv::Scalar(30, 20, 10), 1);
      x0 += len;
    }
    cv::line(img, cv::Point(0, y0 + plankH - 1), cv::Point(cols - 1, y0 + plankH - 1), cv::Scalar(35, 25, 15), 1);
  }
  for (int i = 0; i < (cols * rows) / 20000; ++i) {  // knots and stains
    const cv::Point c(rng.uniformInt(0, cols - 1), rng.uniformInt(0, rows - 1));
    const cv::Vec3b colour = rng.uniform() < 0.5 ? cv::Vec3b(50, 30, 15) : cv::Vec3b(230, 210, 170);
    cv::ellipse(img, c, cv::Size(rng.uniformInt(2, 10), rng.uniformInt(2, 5)), 0, 0, 360, scalarOf(colour), cv::FILLED,
                cv::LINE_8);
  }
  addNoise(img, rng, 8);
  return img;
}

}  // namespace explorb::sim::detail
