// explorb-fuzz-seeds DIR: writes the seed corpora that the project's own writers make into
// DIR/NAME/ (one folder per harness, as in tests/fuzz/corpus/): DDS samples of every type (the DDS
// tests' SampleFactory, serialized by Cyclone), CAN frames and cannelloni datagrams (the protocol
// and transport encoders), a g2o graph (writeG2o), a TUM trajectory (writeTrajectory) and dataset
// folder (as explorb-sim drive writes them), MCAP files (McapWriter) and a tiny vocabulary
// (Vocabulary::train + save). Run once to refresh the committed seeds:
//   build-fuzz/bin/explorb-fuzz-seeds tests/fuzz/corpus
// Not a harness and not a test: a tool of tests/fuzz, built with the fuzz preset.
#include <dds/ddsi/ddsi_cdrstream.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/protocol/Pdo.hpp"
#include "drivers/can/protocol/Sdo.hpp"
#include "drivers/can/transport/Cannelloni.hpp"
#include "drivers/dds/Types.hpp"
#include "drivers/formats/G2o.hpp"
#include "drivers/formats/Tum.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"
#include "sim_bridge/ground/recording/McapWriter.hpp"
#include "tests/integration/dds/SampleFactory.hpp"

namespace fs = std::filesystem;
using namespace explorb;

namespace {

fs::path root;
int failures = 0;

void put(const std::string& harness, const std::string& name, const std::string& bytes) {
  const fs::path dir = root / harness;
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "explorb-fuzz-seeds: cannot write %s\n", (dir / name).c_str());
    ++failures;
  }
}

void check(const std::string& error) {
  if (!error.empty()) {
    std::fprintf(stderr, "explorb-fuzz-seeds: %s\n", error.c_str());
    ++failures;
  }
}

// The harness's type byte, the CDR_LE encapsulation header, the XCDR1 sample as Cyclone writes it.
template <typename T>
void ddsSeed(std::uint8_t typeIndex, const char* name, const T& sample) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);
  dds_stream_write(&os, reinterpret_cast<const char*>(&sample), dds::TypeTraits<T>::descriptor()->m_ops);
  std::string bytes{static_cast<char>(typeIndex), 0x00, 0x01, 0x00, 0x00};
  bytes.append(reinterpret_cast<const char*>(os.m_buffer), os.m_index);
  dds_ostream_fini(&os);
  put("dds_samples", name, bytes);
}

void ddsSeeds() {
  test::Samples s;
  // The order of DdsSamples.cpp's kTypes.
  ddsSeed(0, "image", s.color(1));
  ddsSeed(1, "camera_info", s.cameraInfo(1));
  ddsSeed(2, "laser_scan", s.scan(1));
  ddsSeed(3, "occupancy_grid", s.map(1));
  ddsSeed(4, "pose_stamped", s.groundTruth(1));
  ddsSeed(5, "twist", s.twist(1));
  ddsSeed(6, "clock", s.clock(1));
  ddsSeed(7, "state", s.state(1));
  ddsSeed(8, "pose_graph", s.poseGraph(1));
  ddsSeed(9, "frontiers", s.frontiers(1));
  ddsSeed(10, "timing", s.timing(1));
  ddsSeed(11, "health", s.health(1));
  ddsSeed(12, "command", s.command(1));
}

// CanFrameInput.hpp's records: id (u32 LE), len, 8 data bytes.
std::string records(const std::vector<can::CanFrame>& frames) {
  std::string out;
  for (const can::CanFrame& f : frames) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((f.id >> (8 * i)) & 0xFFU));
    out.push_back(static_cast<char>(f.len));
    for (std::uint8_t b : f.data) out.push_back(static_cast<char>(b));
  }
  return out;
}

void canSeeds() {
  using namespace can::canopen;
  can::CanFrame emcy;
  emcy.id = kEmcy + 1;
  emcy.len = 8;
  emcy.data = {0x10, 0x23, 0x01, 0, 0, 0, 0, 0};  // 0x2310 continuous over-current
  put("can_frames", "startup",
      records({heartbeatFrame(1, NmtState::BootUp), nmtCommand(NmtCommand::Start, 0),
               heartbeatFrame(1, NmtState::Operational), heartbeatFrame(2, NmtState::Operational), syncFrame()}));
  put("can_frames", "pdos",
      records({encode(1, Tpdo1{0x0637, 1200}), encode(2, Tpdo2{-40000}), encode(1, Rpdo1{0x000F, -800}), syncFrame()}));
  put("can_frames", "emergency", records({emcy, heartbeatFrame(1, NmtState::PreOperational)}));

  const SdoAddress status{0x6041, 0};
  put("sdo_responses", "upload",
      records({encodeRequest(1, SdoRequest{SdoRequest::Kind::Upload, status, 0, 4}),
               encodeResponse(1, SdoResponse{SdoResponse::Kind::Uploaded, status, 0x0637, 2})}));
  put("sdo_responses", "download",
      records({encodeRequest(1, SdoRequest{SdoRequest::Kind::Download, {0x6060, 0}, 3, 1}),
               encodeResponse(1, SdoResponse{SdoResponse::Kind::Downloaded, {0x6060, 0}, 0, 0})}));
  put("sdo_responses", "abort",
      records({encodeResponse(
          1,
          SdoResponse{SdoResponse::Kind::Aborted, {0x1017, 0}, static_cast<std::uint32_t>(SdoAbort::ReadOnly), 4})}));

  const std::vector<can::CanFrame> frames = {encode(1, Rpdo1{0x000F, 500}), encode(2, Rpdo1{0x000F, -500}),
                                             syncFrame()};
  std::vector<std::uint8_t> out(can::cannelloni::kHeaderSize + frames.size() * can::cannelloni::kMaxFrameSize);
  const auto datagram = [&](std::size_t n, std::uint8_t seq) {
    const std::size_t size = can::cannelloni::encode(std::span(frames.data(), n), seq, out);
    return std::string(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(size));
  };
  put("cannelloni", "one_frame", datagram(1, 7));
  put("cannelloni", "three_frames", datagram(3, 200));
}

void formatsSeeds() {
  formats::PoseGraph g;
  for (int i = 0; i < 3; ++i) {
    formats::Vertex v;
    v.id = 10 + i;
    v.Twc.translation() = Eigen::Vector3d(0.5 * i, 0.1 * i, 0);
    v.Twc.linear() = Eigen::AngleAxisd(0.2 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    g.vertices.push_back(v);
  }
  for (int i = 0; i < 2; ++i) {
    formats::Edge e;
    e.from = i;
    e.to = i + 1;
    e.information = formats::Mat6::Identity() * (100.0 + i);
    e.weight = formats::dOptimality(e.information);
    g.edges.push_back(e);
  }
  std::ostringstream g2o;
  formats::writeG2o(g2o, g);
  put("g2o", "three_vertices", g2o.str());

  std::vector<formats::tum::StampedPose> poses(3);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    poses[i].stamp = 1.0 + 0.1 * static_cast<double>(i);
    poses[i].pose.translation() = Eigen::Vector3d(0.05 * static_cast<double>(i), 0, 0.3);
    poses[i].pose.linear() =
        Eigen::AngleAxisd(0.1 * static_cast<double>(i), Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  const fs::path trajectory = root / "tum_trajectory" / "three_poses";
  fs::create_directories(trajectory.parent_path());
  check(formats::tum::writeTrajectory(trajectory.string(), poses, "camera in the world"));

  // TumDataset.cpp's parts: rgb.txt, depth.txt, camera-intrinsics.txt, associations.txt.
  const std::string next = "=== next file\n";
  const std::string rgb =
      "# color images\n# rendered by explorb-sim drive\n# timestamp filename\n"
      "1.000000 rgb/1.000000.png\n1.033333 rgb/1.033333.png\n";
  const std::string depth =
      "# depth maps\n# rendered by explorb-sim drive\n# timestamp filename\n"
      "1.000000 depth/1.000000.png\n1.033333 depth/1.033333.png\n";
  const std::string k =
      "5.25000000e+02\t0.00000000e+00\t3.19500000e+02\n0.00000000e+00\t5.25000000e+02\t2.39500000e+02\n"
      "0.00000000e+00\t0.00000000e+00\t1.00000000e+00\n";
  const std::string assoc =
      "1.000000 rgb/1.000000.png 1.000000 depth/1.000000.png\n"
      "1.033333 rgb/1.033333.png 1.033333 depth/1.033333.png\n";
  put("tum_dataset", "lists_and_intrinsics", rgb + next + depth + next + k);
  put("tum_dataset", "associations", rgb + next + depth + next + k + next + assoc);
  put("tum_dataset", "lists_only", rgb + next + depth);
}

void mcapSeeds() {
  const fs::path dir = root / "mcap";
  fs::create_directories(dir);
  gs::McapWriter w;
  check(w.open((dir / "ros2_two_channels").string()));
  const std::uint16_t schema = w.addSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  const std::uint16_t chatter = w.addChannel(schema, "/chatter", "cdr", {{"offered_qos_profiles", ""}});
  const std::uint16_t raw = w.addChannel(0, "/diagnostics", "json");
  const std::uint8_t hello[] = {0x00, 0x01, 0x00, 0x00, 6, 0, 0, 0, 'h', 'e', 'l', 'l', 'o', 0};
  const std::uint8_t json[] = {'{', '}'};
  check(w.write(chatter, 1, 2000, 1990, hello, sizeof hello));
  check(w.write(raw, 1, 1000, 1000, json, sizeof json));
  check(w.write(chatter, 2, 3000, 2990, hello, sizeof hello));
  check(w.close());
}

void vocabularySeed() {
  cv::RNG rng(7);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 4; ++i) {
    cv::Mat d(12, 32, CV_8UC1);
    rng.fill(d, cv::RNG::UNIFORM, 0, 256);
    images.push_back(d);
  }
  const auto v = slam::Vocabulary::train(images, 2, 2);
  const fs::path dir = root / "vocabulary";
  fs::create_directories(dir);
  check(v.save((dir / "k2_levels2").string()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: explorb-fuzz-seeds DIR   (writes DIR/<harness>/<seed>)\n");
    return 2;
  }
  root = argv[1];
  ddsSeeds();
  canSeeds();
  formatsSeeds();
  mcapSeeds();
  vocabularySeed();
  return failures == 0 ? 0 : 1;
}
