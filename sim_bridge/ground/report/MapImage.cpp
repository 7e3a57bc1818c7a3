#include "sim_bridge/ground/report/MapImage.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string_view>
#include <vector>

#include "sim_bridge/simulator/world/FreeSpace.hpp"

namespace explorb::report {
namespace {

namespace fs = std::filesystem;

// Background shades (BGR): walls, free space, unknown / unreachable.
const cv::Vec3b kOccupied(60, 60, 60);
const cv::Vec3b kFree(255, 255, 255);
const cv::Vec3b kUnknown(215, 215, 215);
// Overlay colours (BGR).
const cv::Scalar kGroundTruthColour(0, 160, 0);
const cv::Scalar kEstimateColour(220, 90, 0);
const cv::Scalar kVertexColour(20, 20, 20);
const cv::Scalar kStartColour(0, 0, 200);
const cv::Scalar kTextColour(0, 0, 0);
const cv::Scalar kUninformativeColour(170, 170, 170);

// The base's slices, as the simulator's planner and Collider cut the world (floor excluded).
const std::vector<float> kRobotHeights = {0.05F, 0.15F, 0.25F, 0.35F, 0.45F};
constexpr float kRasterResolution = 0.05F;  // m
constexpr int kMaxSidePx = 4000;            // the upscaling stops before a side passes this

// A sub-range of inferno (dark purple -> orange): clear of the trajectories' green and blue and
// readable on white.
constexpr double kColourLo = 0.10, kColourHi = 0.85;

cv::Scalar weightColour(double t) {  // t in [0, 1]
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat coloured;
    cv::applyColorMap(ramp, coloured, cv::COLORMAP_INFERNO);
    return coloured;
  }();
  const double u = kColourLo + std::clamp(t, 0.0, 1.0) * (kColourHi - kColourLo);
  const cv::Vec3b c = lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(u * 255)));
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

[[gnu::format(printf, 1, 2)]] std::string formatted(const char* format, ...) {
  std::array<char, 128> buf{};
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(buf.data(), buf.size(), format, args);
  va_end(args);
  return buf.data();
}

struct Box {
  double minX{std::numeric_limits<double>::infinity()}, minY{minX};
  double maxX{-std::numeric_limits<double>::infinity()}, maxY{maxX};
  void add(double x, double y) {
    minX = std::min(minX, x);
    minY = std::min(minY, y);
    maxX = std::max(maxX, x);
    maxY = std::max(maxY, y);
  }
};

// Where world positions land in the cropped, scaled image.
struct View {
  double left{0}, top{0};  // world x of the image's left edge, world y of its top edge
  double pxPerM{1};
  [[nodiscard]] cv::Point px(double x, double y) const {
    return {static_cast<int>(std::lround((x - left) * pxPerM)), static_cast<int>(std::lround((top - y) * pxPerM))};
  }
};

// The background cropped to `box` (grown to whole cells; outside the background: unknown) and
// scaled by a whole factor with nearest-neighbour cells.
cv::Mat crop(const Background& bg, const Box& box, View& view) {
  const double res = bg.resolution;
  const int col0 = static_cast<int>(std::floor((box.minX - bg.originX) / res));
  const int col1 = static_cast<int>(std::ceil((box.maxX - bg.originX) / res));
  // Rows count down from the image's top, whose outer edge is at originY + rows * res.
  const double imageTop = bg.originY + bg.image.rows * res;
  const int row0 = static_cast<int>(std::floor((imageTop - box.maxY) / res));
  const int row1 = static_cast<int>(std::ceil((imageTop - box.minY) / res));
  const int w = std::max(1, col1 - col0), h = std::max(1, row1 - row0);
  cv::Mat out(h, w, CV_8UC3, cv::Scalar(kUnknown[0], kUnknown[1], kUnknown[2]));
  const cv::Rect wanted(col0, row0, w, h);
  const cv::Rect inside = wanted & cv::Rect(0, 0, bg.image.cols, bg.image.rows);
  if (inside.area() > 0) bg.image(inside).copyTo(out(inside - wanted.tl()));
  int k = std::max(1, static_cast<int>(std::ceil(static_cast<double>(kMinWidthPx) / w)));
  while (k > 1 && std::max(w, h) * k > kMaxSidePx) --k;
  if (k > 1) cv::resize(out, out, {}, k, k, cv::INTER_NEAREST);
  view.left = bg.originX + col0 * res;
  view.top = imageTop - row0 * res;
  view.pxPerM = k / res;
  return out;
}

// 1, 2 or 5 times a power of ten, near a fifth of the image's width.
double scaleBarLength(double widthM) {
  const double target = widthM / 5;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  double best = decade;
  for (const double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * decade <= target * 1.5) best = f * decade;
  }
  return best;
}

void drawPolyline(cv::Mat& img, const View& view, const std::vector<formats::tum::StampedPose>& poses,
                  const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> pts;
  pts.reserve(poses.size());
  for (const auto& p : poses) pts.push_back(view.px(p.pose.translation().x(), p.pose.translation().y()));
  if (pts.size() == 1) cv::circle(img, pts[0], thickness, colour, cv::FILLED, cv::LINE_AA);
  if (pts.size() > 1) cv::polylines(img, pts, false, colour, thickness, cv::LINE_AA);
}

struct Ui {
  double font;
  int thick, line;  // text thickness, line height in px
};

struct LegendRow {
  std::string text;
  enum class Sample { None, Line, Dot, Marker, ColourBar } sample;
  cv::Scalar colour;
  int thickness{1};  // of a line sample, in ui.thick
};

std::vector<LegendRow> legendRows(const RunFolder& run, const TrajectoryErrors& errors, double wLo, double wHi) {
  using S = LegendRow::Sample;
  std::vector<LegendRow> rows;
  if (errors.ate) {
    rows.push_back(
        {formatted("ATE %.3f m RMSE (SE(3)-aligned, %zu pairs)", errors.ate->rmse, errors.ate->pairs), S::None, {}, 1});
    if (errors.unalignedRmse)
      rows.push_back({formatted("unaligned: %.3f m RMSE", *errors.unalignedRmse), S::None, {}, 1});
  } else {
    rows.push_back({"ATE n/a: " + errors.ateError.substr(0, errors.ateError.find(" (")), S::None, {}, 1});
  }
  const auto status = [&](const char* name) {
    const FileStatus st = run.file(name).status;
    const bool empty = (std::string_view(name) == "trajectory.tum" ? run.estimate : run.groundTruth).empty();
    return st != FileStatus::Ok ? std::string(": ") + toString(st) : empty ? std::string(": no poses") : std::string();
  };
  rows.push_back({"ground truth" + status("ground_truth.tum"), S::Line, kGroundTruthColour, 1});
  rows.push_back({"estimate (trajectory.tum)" + status("trajectory.tum"), S::Line, kEstimateColour, 2});
  if (run.poseGraph) {
    rows.push_back({"keyframes, camera position (" + std::to_string(run.poseGraph->vertices.size()) + ")", S::Dot,
                    kVertexColour, 1});
    if (wHi > 0) {
      rows.push_back({"edges (" + std::to_string(run.poseGraph->edges.size()) + ") by weight, log " +
                          formatted("%.3g..%.3g", wLo, wHi),
                      S::ColourBar,
                      {},
                      1});
    }
  } else {
    rows.push_back({"pose graph: " + std::string(toString(run.file("pose_graph.g2o").status)), S::None, {}, 1});
  }
  rows.push_back({"start", S::Marker, kStartColour, 1});
  return rows;
}

// The legend with the scale bar as its last row, on a white strip at least the map's width.
cv::Mat legendPanel(const std::vector<LegendRow>& rows, const Ui& ui, double pxPerM, int mapWidth) {
  using S = LegendRow::Sample;
  const int pad = ui.line / 2, sample = 3 * ui.line;
  int textW = 0, base = 0;
  for (const LegendRow& r : rows)
    textW = std::max(textW, cv::getTextSize(r.text, cv::FONT_HERSHEY_SIMPLEX, ui.font, ui.thick, &base).width);
  const double barM = scaleBarLength(mapWidth / pxPerM);
  const int bar = static_cast<int>(std::lround(barM * pxPerM));
  const std::string label = barM >= 1 ? formatted("%.0f m", barM) : formatted("%.1f m", barM);
  const cv::Size labelSize = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, ui.font, ui.thick, &base);
  const int width = std::max({mapWidth, 2 * pad + sample + pad + textW, 2 * pad + bar + pad + labelSize.width});
  cv::Mat panel(2 * pad + static_cast<int>(rows.size() + 1) * ui.line, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(panel, {0, 0}, {width - 1, 0}, cv::Scalar(120, 120, 120), 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const LegendRow& r = rows[i];
    const int y = pad + static_cast<int>(i) * ui.line + ui.line / 2;  // the row's middle
    const int x0 = pad, x1 = x0 + sample;
    switch (r.sample) {
      case S::Line:
        cv::line(panel, {x0, y}, {x1, y}, r.colour, r.thickness * ui.thick, cv::LINE_AA);
        break;
      case S::Dot:
        cv::circle(panel, {(x0 + x1) / 2, y}, 2 + ui.thick, r.colour, cv::FILLED, cv::LINE_AA);
        break;
      case S::Marker:
        cv::drawMarker(panel, {(x0 + x1) / 2, y}, r.colour, cv::MARKER_TRIANGLE_UP, ui.line * 3 / 4, 2 * ui.thick);
        break;
      case S::ColourBar:
        for (int x = x0; x <= x1; ++x) {
          cv::line(panel, {x, y - ui.line / 4}, {x, y + ui.line / 4},
                   weightColour(static_cast<double>(x - x0) / (x1 - x0)), 1);
        }
        break;
      case S::None:
        break;
    }
    const int tx = r.sample == S::None ? x0 : x1 + pad;
    cv::putText(panel, r.text, {tx, y + ui.line / 4}, cv::FONT_HERSHEY_SIMPLEX, ui.font, kTextColour, ui.thick,
                cv::LINE_AA);
  }
  // The scale bar: its ends ticked upwards, its length to its right.
  const int bx0 = pad, bx1 = bx0 + bar, by = pad + static_cast<int>(rows.size()) * ui.line + ui.line * 3 / 4,
            tick = ui.line / 3;
  cv::line(panel, {bx0, by}, {bx1, by}, kTextColour, 2 * ui.thick);
  cv::line(panel, {bx0, by - tick}, {bx0, by}, kTextColour, 2 * ui.thick);
  cv::line(panel, {bx1, by - tick}, {bx1, by}, kTextColour, 2 * ui.thick);
  cv::putText(panel, label, {bx1 + pad, by}, cv::FONT_HERSHEY_SIMPLEX, ui.font, kTextColour, ui.thick, cv::LINE_AA);
  return panel;
}

}  // namespace

std::optional<Eigen::Vector2d> startPosition(const RunFolder& run) {
  const auto& poses = !run.groundTruth.empty() ? run.groundTruth : run.estimate;
  if (poses.empty()) return std::nullopt;
  const auto first =
      std::min_element(poses.begin(), poses.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  return first->pose.translation().head<2>();
}

std::variant<Background, std::string> loadMapServerMap(const std::string& yamlPath) {
  Background bg;
  std::string image;
  double originYaw = 0, occupied = 0, free = 0;
  int negate = 0;
  try {
    const YAML::Node root = YAML::LoadFile(yamlPath);
    if (!root.IsMap()) return yamlPath + ": expected a map_server map description (image, resolution, origin, ...)";
    for (const char* key : {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
      if (!root[key])
        return yamlPath + ": no '" + key +
               "' (expected map_server's image, resolution, origin, occupied_thresh, free_thresh)";
    }
    image = root["image"].as<std::string>();
    bg.resolution = root["resolution"].as<double>();
    const YAML::Node origin = root["origin"];
    if (!origin.IsSequence() || origin.size() != 3) {
      return yamlPath + ":" + std::to_string(origin.Mark().line + 1) + ": origin: expected [x, y, yaw]";
    }
    bg.originX = origin[0].as<double>();
    bg.originY = origin[1].as<double>();
    originYaw = origin[2].as<double>();
    negate = root["negate"] ? root["negate"].as<int>() : 0;
    occupied = root["occupied_thresh"].as<double>();
    free = root["free_thresh"].as<double>();
    if (root["mode"] && root["mode"].as<std::string>() != "trinary") {
      return yamlPath + ": mode '" + root["mode"].as<std::string>() + "' (expected trinary, the default)";
    }
  } catch (const YAML::Exception& e) {
    return yamlPath + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg + " (expected a map_server map.yaml)";
  }
  if (!(bg.resolution > 0) || !std::isfinite(bg.originX) || !std::isfinite(bg.originY)) {
    return yamlPath + ": expected a positive resolution and a finite origin";
  }
  if (originYaw != 0)
    return yamlPath + ": origin yaw " + formatted("%g", originYaw) + " (expected 0: rotated maps are not drawn)";
  if (negate != 0 && negate != 1) return yamlPath + ": negate " + std::to_string(negate) + " (expected 0 or 1)";
  if (!(free >= 0 && free <= occupied && occupied <= 1)) {
    return yamlPath + ": expected 0 <= free_thresh <= occupied_thresh <= 1";
  }
  fs::path imagePath(image);
  if (imagePath.is_relative()) imagePath = fs::path(yamlPath).parent_path() / imagePath;
  const cv::Mat gray = cv::imread(imagePath.string(), cv::IMREAD_GRAYSCALE);
  if (gray.empty()) return imagePath.string() + ": cannot read (expected the map image " + yamlPath + " names)";
  // map_server's trinary rule: occupancy p = (255 - v) / 255 (v / 255 when negated).
  bg.image.create(gray.rows, gray.cols, CV_8UC3);
  for (int r = 0; r < gray.rows; ++r) {
    for (int c = 0; c < gray.cols; ++c) {
      const double v = gray.at<std::uint8_t>(r, c) / 255.0;
      const double p = negate != 0 ? v : 1 - v;
      bg.image.at<cv::Vec3b>(r, c) = p > occupied ? kOccupied : p < free ? kFree : kUnknown;
    }
  }
  bg.description = imagePath.string() + " (map_server map)";
  return bg;
}

Background rasterisedBackground(const sim::World& world, double startX, double startY) {
  const sim::FreeSpaceGrid grid =
      sim::rasteriseCollision(world, kRobotHeights, kRasterResolution, static_cast<float>(kMarginM));
  const std::vector<std::uint8_t> reachable =
      grid.reachableFrom(static_cast<float>(startX), static_cast<float>(startY));
  Background bg;
  bg.resolution = grid.resolution;
  bg.originX = grid.originX;
  bg.originY = grid.originY;
  bg.image.create(grid.rows, grid.cols, CV_8UC3);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const auto i = static_cast<std::size_t>(r * grid.cols + c);
      bg.image.at<cv::Vec3b>(grid.rows - 1 - r, c) = grid.occupied[i] != 0 ? kOccupied
                                                     : reachable[i] != 0   ? kFree
                                                                           : kUnknown;
    }
  }
  bg.description = "collision geometry of " + world.name + " cut at 0.05..0.45 m";
  return bg;
}

cv::Mat drawMap(const Background& background, const RunFolder& run, const TrajectoryErrors& errors) {
  Box box;
  for (const auto* poses : {&run.groundTruth, &run.estimate}) {
    for (const auto& p : *poses) box.add(p.pose.translation().x(), p.pose.translation().y());
  }
  double wLo = std::numeric_limits<double>::infinity(), wHi = 0;
  if (run.poseGraph) {
    for (const formats::Vertex& v : run.poseGraph->vertices) box.add(v.Twc.translation().x(), v.Twc.translation().y());
    for (const formats::Edge& e : run.poseGraph->edges) {
      if (e.weight > 0) {
        wLo = std::min(wLo, e.weight);
        wHi = std::max(wHi, e.weight);
      }
    }
  }
  if (box.minX > box.maxX) {  // nothing to draw (a run without trajectories): the whole background
    box.add(background.originX + kMarginM, background.originY + kMarginM);
    box.add(background.originX + background.image.cols * background.resolution - kMarginM,
            background.originY + background.image.rows * background.resolution - kMarginM);
  }
  box.minX -= kMarginM;
  box.minY -= kMarginM;
  box.maxX += kMarginM;
  box.maxY += kMarginM;

  View view;
  cv::Mat img = crop(background, box, view);
  const double s = std::max(1.0, img.cols / 1000.0);
  const Ui ui{0.5 * s, static_cast<int>(std::lround(s)), static_cast<int>(std::lround(22 * s))};

  if (run.poseGraph) {
    const auto& g = *run.poseGraph;
    const double logLo = std::log(wLo), logSpan = std::log(wHi) - std::log(wLo);
    for (const formats::Edge& e : g.edges) {
      const auto& a = g.vertices[static_cast<std::size_t>(e.from)].Twc.translation();
      const auto& b = g.vertices[static_cast<std::size_t>(e.to)].Twc.translation();
      const cv::Scalar colour = e.weight > 0 ? weightColour(logSpan > 0 ? (std::log(e.weight) - logLo) / logSpan : 1.0)
                                             : kUninformativeColour;
      cv::line(img, view.px(a.x(), a.y()), view.px(b.x(), b.y()), colour, 2 * ui.thick, cv::LINE_AA);
    }
  }
  // The estimate under the thinner ground truth, so that both show where they agree.
  drawPolyline(img, view, run.estimate, kEstimateColour, 2 * ui.thick);
  drawPolyline(img, view, run.groundTruth, kGroundTruthColour, ui.thick);
  if (run.poseGraph) {
    for (const formats::Vertex& v : run.poseGraph->vertices) {
      cv::circle(img, view.px(v.Twc.translation().x(), v.Twc.translation().y()), 2 + ui.thick, kVertexColour,
                 cv::FILLED, cv::LINE_AA);
    }
  }
  if (const auto start = startPosition(run)) {
    cv::drawMarker(img, view.px(start->x(), start->y()), kStartColour, cv::MARKER_TRIANGLE_UP, ui.line, 2 * ui.thick);
  }
  // The legend and the scale bar below the map, so that they hide nothing of it.
  const cv::Mat panel = legendPanel(legendRows(run, errors, wLo, wHi), ui, view.pxPerM, img.cols);
  if (panel.cols > img.cols) {
    cv::copyMakeBorder(img, img, 0, 0, 0, panel.cols - img.cols, cv::BORDER_CONSTANT,
                       cv::Scalar(kUnknown[0], kUnknown[1], kUnknown[2]));
  }
  cv::vconcat(img, panel, img);
  return img;
}

}  // namespace explorb::report
