#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/formats/AtomicFile.hpp"
#include "drivers/dds/Topics.hpp"
#include "sim_bridge/ground/station/Views.hpp"

namespace explorb::gs {
namespace {

using dds::qosOf;

// What the snapshot draws, copied out of the DDS loans.
struct Scene {
  cv::Mat grid;  // CV_8UC3, already coloured; empty if no map
  double resolution{0.05}, originX{0}, originY{0};
  std::vector<cv::Point2d> vertices;
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  std::vector<double> weights;
  std::vector<cv::Point2d> frontiers;
  int chosen{-1};
};

void take(dds::Reader<dds::OccupancyGrid>& r, Scene& s, bool& got) {
  r.take([&](const dds::OccupancyGrid& m, const dds_sample_info_t&) {
    s.grid = cv::Mat(static_cast<int>(m.info.height), static_cast<int>(m.info.width), CV_8UC3);
    for (std::uint32_t y = 0; y < m.info.height; ++y) {
      for (std::uint32_t x = 0; x < m.info.width; ++x) {
        const std::int8_t v = m.data._buffer[y * m.info.width + x];
        const auto g = static_cast<std::uint8_t>(v < 0 ? 160 : 255 - v * 255 / 100);
        s.grid.at<cv::Vec3b>(static_cast<int>(m.info.height - 1 - y), static_cast<int>(x)) = {g, g, g};  // y up
      }
    }
    s.resolution = m.info.resolution;
    s.originX = m.info.origin.position.x;
    s.originY = m.info.origin.position.y;
    got = true;
  });
}

void take(dds::Reader<dds::PoseGraph>& r, Scene& s, bool& got) {
  r.take([&](const dds::PoseGraph& m, const dds_sample_info_t&) {
    s.vertices.clear();
    s.edges.clear();
    s.weights.clear();
    std::vector<std::uint32_t> ids;
    for (std::uint32_t i = 0; i < m.vertices._length; ++i) {
      ids.push_back(m.vertices._buffer[i].id);
      s.vertices.emplace_back(m.vertices._buffer[i].pose.position.x, m.vertices._buffer[i].pose.position.y);
    }
    auto index = [&](std::uint32_t id) {
      return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
    };
    for (std::uint32_t i = 0; i < m.edges._length; ++i) {
      const std::size_t a = index(m.edges._buffer[i].from_id), b = index(m.edges._buffer[i].to_id);
      if (a < ids.size() && b < ids.size()) {
        s.edges.emplace_back(a, b);
        s.weights.push_back(m.edges._buffer[i].weight);
      }
    }
    got = true;
  });
}

void take(dds::Reader<dds::Frontiers>& r, Scene& s, bool& got) {
  r.take([&](const dds::Frontiers& m, const dds_sample_info_t&) {
    s.frontiers.clear();
    s.chosen = -1;
    for (std::uint32_t i = 0; i < m.candidates._length; ++i) {
      s.frontiers.emplace_back(m.candidates._buffer[i].position.x, m.candidates._buffer[i].position.y);
      if (static_cast<std::int32_t>(m.candidates._buffer[i].id) == m.chosen_id) s.chosen = static_cast<int>(i);
    }
    got = true;
  });
}

cv::Mat draw(const Scene& s, const SnapshotResult& r) {
  constexpr int kMinSide = 400;
  cv::Mat img = s.grid.empty() ? cv::Mat(kMinSide, kMinSide, CV_8UC3, cv::Scalar(160, 160, 160)) : s.grid.clone();
  const double scale = std::max(1.0, kMinSide / static_cast<double>(std::min(img.cols, img.rows)));
  cv::resize(img, img, {}, scale, scale, cv::INTER_NEAREST);
  const double res = s.resolution / scale;
  const double ox = s.grid.empty() ? -10.0 : s.originX, oy = s.grid.empty() ? -10.0 : s.originY;
  const double pxPerM = s.grid.empty() ? kMinSide / 20.0 : 1.0 / res;
  auto px = [&](const cv::Point2d& m) {
    return cv::Point(static_cast<int>((m.x - ox) * pxPerM), img.rows - 1 - static_cast<int>((m.y - oy) * pxPerM));
  };
  const double wmax = s.weights.empty() ? 1.0 : std::max(1e-9, *std::max_element(s.weights.begin(), s.weights.end()));
  for (std::size_t i = 0; i < s.edges.size(); ++i) {
    const double t = s.weights[i] / wmax;  // strong edges red, weak blue
    cv::line(img, px(s.vertices[s.edges[i].first]), px(s.vertices[s.edges[i].second]),
             cv::Scalar(255 * (1 - t), 0, 255 * t), 2, cv::LINE_AA);
  }
  for (const auto& v : s.vertices) cv::circle(img, px(v), 3, cv::Scalar(0, 120, 0), cv::FILLED, cv::LINE_AA);
  for (std::size_t i = 0; i < s.frontiers.size(); ++i) {
    const bool chosen = static_cast<int>(i) == s.chosen;
    cv::drawMarker(img, px(s.frontiers[i]), chosen ? cv::Scalar(0, 200, 255) : cv::Scalar(200, 0, 200),
                   chosen ? cv::MARKER_STAR : cv::MARKER_DIAMOND, chosen ? 18 : 10, 2);
  }
  const std::string legend = std::string(r.map ? "map" : "no map yet") + ", " +
                             (r.graph ? "pose graph" : "no pose graph yet") + ", " +
                             (r.frontiers ? "frontiers" : "no frontiers yet");
  cv::putText(img, legend, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

}  // namespace

SnapshotResult snapshot(const dds::Participant& p, const std::string& dir, double seconds) {
  SnapshotResult result;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return SnapshotResult::failed("cannot create " + dir + ": " + ec.message());
  auto map = dds::Reader<dds::OccupancyGrid>::create(p, "rt/map", qosOf("rt/map"));
  auto graph = dds::Reader<dds::PoseGraph>::create(p, "rt/explorb/pose_graph", qosOf("rt/explorb/pose_graph"));
  auto frontiers = dds::Reader<dds::Frontiers>::create(p, "rt/explorb/frontiers", qosOf("rt/explorb/frontiers"));
  for (auto* s :
       {std::get_if<dds::Status>(&map), std::get_if<dds::Status>(&graph), std::get_if<dds::Status>(&frontiers)}) {
    if (s != nullptr) return SnapshotResult::failed(s->message());
  }
  Scene scene;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && !(result.map && result.graph && result.frontiers)) {
    take(std::get<0>(map), scene, result.map);
    take(std::get<0>(graph), scene, result.graph);
    take(std::get<0>(frontiers), scene, result.frontiers);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  result.png = (std::filesystem::path(dir) / "snapshot.png").string();
  const std::filesystem::path part = formats::partPathOf(result.png, true);
  if (!cv::imwrite(part.string(), draw(scene, result))) return SnapshotResult::failed("cannot write " + part.string());
  if (std::string e = formats::commitPart(part, result.png); !e.empty()) return SnapshotResult::failed(e);
  return result;
}

}  // namespace explorb::gs
