#include "sim_bridge/ground/station/Schemas.hpp"

#include <map>
#include <vector>

namespace explorb::gs {
namespace {

struct Definition {
  const char* text;
  std::vector<const char*> uses;  // direct dependencies, "pkg/msg/Type"
};

// Generated from drivers/dds/msg/explorb_msgs/msg/*.msg (ExplorbMsgSchemas.cpp).
}  // namespace
const std::map<std::string, std::string>& explorbMsgDefinitions();
namespace {

const std::map<std::string, Definition>& standard() {
  static const std::map<std::string, Definition> defs = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/msg/Pose",
       {"Point position\nQuaternion orientation\n", {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseStamped",
       {"std_msgs/Header header\nPose pose\n", {"std_msgs/msg/Header", "geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/Twist", {"Vector3 linear\nVector3 angular\n", {"geometry_msgs/msg/Vector3"}}},
      {"sensor_msgs/msg/Image",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 "
        "step\nuint8[] data\n",
        {"std_msgs/msg/Header"}}},
      {"sensor_msgs/msg/RegionOfInterest",
       {"uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n", {}}},
      {"sensor_msgs/msg/CameraInfo",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\nfloat64[9] k\n"
        "float64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n",
        {"std_msgs/msg/Header", "sensor_msgs/msg/RegionOfInterest"}}},
      {"sensor_msgs/msg/LaserScan",
       {"std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\nfloat32 "
        "time_increment\n"
        "float32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n",
        {"std_msgs/msg/Header"}}},
      {"nav_msgs/msg/MapMetaData",
       {"builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose "
        "origin\n",
        {"builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose"}}},
      {"nav_msgs/msg/OccupancyGrid",
       {"std_msgs/Header header\nMapMetaData info\nint8[] data\n",
        {"std_msgs/msg/Header", "nav_msgs/msg/MapMetaData"}}},
      {"rosgraph_msgs/msg/Clock", {"builtin_interfaces/Time clock\n", {"builtin_interfaces/msg/Time"}}},
  };
  return defs;
}

// Dependencies of an explorb_msgs type, read off its text (fields whose type names a package type).
std::vector<std::string> usesOf(const std::string& text, const std::string& pkg) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? text.size() : end + 1;
    line = line.substr(0, line.find('#'));
    std::string type = line.substr(0, line.find(' '));
    if (type.empty() || line.find('=') != std::string::npos) continue;
    if (const auto b = type.find('['); b != std::string::npos) type = type.substr(0, b);
    if (type.find('/') != std::string::npos) {
      out.push_back(type.substr(0, type.find('/')) + "/msg/" + type.substr(type.find('/') + 1));
    } else if (!type.empty() && type[0] >= 'A' && type[0] <= 'Z') {
      out.push_back(pkg + "/msg/" + type);
    }
  }
  return out;
}

bool lookup(const std::string& type, std::string& text, std::vector<std::string>& uses) {
  if (const auto it = standard().find(type); it != standard().end()) {
    text = it->second.text;
    uses.assign(it->second.uses.begin(), it->second.uses.end());
    return true;
  }
  if (const auto it = explorbMsgDefinitions().find(type); it != explorbMsgDefinitions().end()) {
    text = it->second;
    uses = usesOf(text, "explorb_msgs");
    return true;
  }
  return false;
}

}  // namespace

std::string ros2MsgSchema(std::string_view rosType) {
  std::string text;
  std::vector<std::string> pending;
  if (!lookup(std::string(rosType), text, pending)) return {};
  std::string out = text;
  std::vector<std::string> done{std::string(rosType)};
  while (!pending.empty()) {  // depth-first, each dependency once
    const std::string dep = pending.front();
    pending.erase(pending.begin());
    bool seen = false;
    for (const auto& d : done) seen = seen || d == dep;
    if (seen) continue;
    std::vector<std::string> uses;
    if (!lookup(dep, text, uses)) continue;
    done.push_back(dep);
    const std::string shortName = dep.substr(0, dep.find('/')) + "/" + dep.substr(dep.rfind('/') + 1);
    out += "================================================================================\nMSG: " + shortName +
           "\n" + text;
    pending.insert(pending.end(), uses.begin(), uses.end());
  }
  return out;
}

}  // namespace explorb::gs
