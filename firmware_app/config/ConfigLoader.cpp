#include "firmware_app/config/ConfigLoader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <vector>

namespace explorb::app {
namespace {

enum class Kind { Bool, Integer, Number, Text, Choice };  // Choice: one of `choices`, set() gets its index

// One configuration entry: where it lives, what it accepts, and where it goes.
struct Entry {
  std::string_view section;
  std::string_view key;
  Kind kind;
  double min;
  double max;
  std::string_view unit;
  std::function<void(Options&, double)> set;                    // bools arrive as 0/1
  std::function<void(Options&, const std::string&)> setText{};  // Kind::Text; max = longest length
  std::span<const std::string_view> choices{};                  // Kind::Choice: the enum's names by value
};

const std::vector<Entry>& schema() {
  static const std::vector<Entry> entries = {
      {"run", "duration_s", Kind::Number, 0.0, 86400.0, "s", [](Options& o, double v) { o.run.durationS = v; }},
      {"run", "output_dir", Kind::Text, 0, 4096, "characters (a folder)", nullptr,
       [](Options& o, const std::string& v) { o.run.outputDir = v; }},
      {"run", "finish_timeout_s", Kind::Number, 0, 3600, "s", [](Options& o, double v) { o.run.finishTimeoutS = v; }},
      {"realtime", "lock_memory", Kind::Bool, 0, 1, "", [](Options& o, double v) { o.realtime.lockMemory = v != 0.0; }},
      {"realtime", "prefault_heap_mib", Kind::Integer, 0, 4096, "MiB",
       [](Options& o, double v) { o.realtime.prefaultHeapMiB = static_cast<std::uint32_t>(v); }},
      {"realtime", "sched_fifo", Kind::Bool, 0, 1, "", [](Options& o, double v) { o.realtime.schedFifo = v != 0.0; }},
      {"realtime", "cpu_affinity", Kind::Bool, 0, 1, "",
       [](Options& o, double v) { o.realtime.cpuAffinity = v != 0.0; }},
      {"realtime", "cpu_latency_qos", Kind::Bool, 0, 1, "",
       [](Options& o, double v) { o.realtime.cpuLatencyQos = v != 0.0; }},
      {"dds", "domain_id", Kind::Integer, 0, 232, "",
       [](Options& o, double v) { o.dds.domainId = static_cast<std::uint32_t>(v); }},
      {"dds", "deployment_xml", Kind::Text, 0, 65536, "characters", nullptr,
       [](Options& o, const std::string& v) { o.dds.deploymentXml = v; }},
      {"can", "transport", Kind::Choice, 0, 0, "",
       [](Options& o, double v) { o.can.transport = static_cast<CanTransport>(v); }, nullptr, kCanTransportNames},
      {"can", "interface", Kind::Text, 0, 15, "characters", nullptr,
       [](Options& o, const std::string& v) { o.can.interface = v; }},
      {"can", "udp_local_port", Kind::Integer, 1, 65535, "",
       [](Options& o, double v) { o.can.udpLocalPort = static_cast<std::uint32_t>(v); }},
      {"can", "udp_remote_host", Kind::Text, 0, 15, "characters (IPv4)", nullptr,
       [](Options& o, const std::string& v) { o.can.udpRemoteHost = v; }},
      {"can", "udp_remote_port", Kind::Integer, 1, 65535, "",
       [](Options& o, double v) { o.can.udpRemotePort = static_cast<std::uint32_t>(v); }},
      {"can", "left_node", Kind::Integer, 1, 127, "",
       [](Options& o, double v) { o.can.leftNode = static_cast<std::uint32_t>(v); }},
      {"can", "right_node", Kind::Integer, 1, 127, "",
       [](Options& o, double v) { o.can.rightNode = static_cast<std::uint32_t>(v); }},
      {"can", "counts_per_rev", Kind::Number, 1, 1e7, "counts", [](Options& o, double v) { o.can.countsPerRev = v; }},
      {"slam", "enabled", Kind::Bool, 0, 1, "", [](Options& o, double v) { o.slam.enabled = v != 0.0; }},
      {"camera", "width", Kind::Integer, 64, 4096, "px",
       [](Options& o, double v) { o.camera.width = static_cast<int>(v); }},
      {"camera", "height", Kind::Integer, 48, 4096, "px",
       [](Options& o, double v) { o.camera.height = static_cast<int>(v); }},
      {"camera", "fx", Kind::Number, 1, 1e5, "px", [](Options& o, double v) { o.camera.fx = v; }},
      {"camera", "fy", Kind::Number, 1, 1e5, "px", [](Options& o, double v) { o.camera.fy = v; }},
      {"camera", "cx", Kind::Number, 0, 1e5, "px", [](Options& o, double v) { o.camera.cx = v; }},
      {"camera", "cy", Kind::Number, 0, 1e5, "px", [](Options& o, double v) { o.camera.cy = v; }},
      {"camera", "baseline", Kind::Number, 0.001, 10, "m", [](Options& o, double v) { o.camera.baseline = v; }},
      {"slam.orb", "features", Kind::Integer, 50, 20000, "keypoints per frame",
       [](Options& o, double v) { o.slam.orb.features = static_cast<int>(v); }},
      {"slam.orb", "scale_factor", Kind::Number, 1.05, 2, "between pyramid levels",
       [](Options& o, double v) { o.slam.orb.scaleFactor = static_cast<float>(v); }},
      {"slam.orb", "levels", Kind::Integer, 1, 16, "pyramid levels",
       [](Options& o, double v) { o.slam.orb.levels = static_cast<int>(v); }},
      {"slam.orb", "fast_threshold", Kind::Integer, 1, 254, "intensity",
       [](Options& o, double v) { o.slam.orb.fastThreshold = static_cast<int>(v); }},
      {"slam.orb", "fast_min_threshold", Kind::Integer, 1, 254, "intensity, at most slam.orb.fast_threshold",
       [](Options& o, double v) { o.slam.orb.fastMinThreshold = static_cast<int>(v); }},
      {"slam", "vocabulary", Kind::Text, 0, 4096, "characters (a file path, or none)", nullptr,
       [](Options& o, const std::string& v) { o.slam.vocabulary = v; }},
      {"slam", "wheel_odometry", Kind::Bool, 0, 1, "", [](Options& o, double v) { o.slam.wheelOdometry = v != 0.0; }},
      {"clock", "source", Kind::Choice, 0, 0, "",
       [](Options& o, double v) { o.clock.source = static_cast<ClockSource>(v); }, nullptr, kClockSourceNames},
      {"clock", "lost_after_s", Kind::Number, 0.1, 60, "s", [](Options& o, double v) { o.clock.lostAfterS = v; }},
      {"mission", "mode", Kind::Choice, 0, 0, "",
       [](Options& o, double v) { o.mission.mode = static_cast<MissionMode>(v); }, nullptr, kMissionModeNames},
      {"mission", "route", Kind::Text, 0, 4096, "characters (a route file)", nullptr,
       [](Options& o, const std::string& v) { o.mission.route = v; }},
      {"mission", "start_x", Kind::Number, -1e4, 1e4, "m", [](Options& o, double v) { o.mission.startX = v; }},
      {"mission", "start_y", Kind::Number, -1e4, 1e4, "m", [](Options& o, double v) { o.mission.startY = v; }},
      {"mission", "start_yaw", Kind::Number, -7, 7, "rad", [](Options& o, double v) { o.mission.startYaw = v; }},
      {"mission", "max_linear", Kind::Number, 0.01, 2, "m/s", [](Options& o, double v) { o.mission.maxLinear = v; }},
      {"mission", "max_angular", Kind::Number, 0.01, 5, "rad/s",
       [](Options& o, double v) { o.mission.maxAngular = v; }},
      {"mission", "lost_timeout_s", Kind::Number, 0, 3600, "s",
       [](Options& o, double v) { o.mission.lostTimeoutS = v; }},
  };
  return entries;
}

std::string expected(const Entry& e) {
  std::ostringstream os;
  switch (e.kind) {
    case Kind::Bool:
      return "true or false";
    case Kind::Text:
      os << "a string of at most " << e.max << " characters";
      return os.str();
    case Kind::Choice: {
      std::string list;
      for (const std::string_view c : e.choices) list += (list.empty() ? "" : ", ") + std::string(c);
      return "one of " + list;
    }
    case Kind::Integer:
      os << "an integer in " << e.min << ".." << e.max;
      break;
    case Kind::Number:
      os << "a number in " << e.min << ".." << e.max;
      break;
  }
  if (!e.unit.empty()) os << " (" << e.unit << ")";
  return os.str();
}

// The sections (section empty), or the keys and subsections of one, in the schema's order.
std::string known(std::string_view section) {
  std::vector<std::string_view> names;
  for (const Entry& e : schema()) {
    const std::string_view s = e.section;
    std::string_view name;
    if (section.empty()) {
      name = s.substr(0, s.find('.'));
    } else if (s == section) {
      name = e.key;
    } else if (s.size() > section.size() && s.starts_with(section) && s[section.size()] == '.') {
      name = s.substr(section.size() + 1);  // a subsection: "orb" of "slam"
    } else {
      continue;
    }
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  std::string out;
  for (const std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "\"" + n.Scalar() + "\"";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// The index of `v` among the entry's choices, -1 when it is none of them.
int choiceOf(const Entry& e, const std::string& v) {
  const auto at = std::find(e.choices.begin(), e.choices.end(), v);
  return at == e.choices.end() ? -1 : static_cast<int>(at - e.choices.begin());
}

// Converts one scalar per the entry's kind; an error text when it does not fit.
std::variant<double, std::string> convert(const Entry& e, const YAML::Node& n) {
  const std::string bad = "expected " + expected(e) + ", got " + describe(n);
  if (!n.IsScalar()) return bad;
  const std::string& s = n.Scalar();
  if (e.kind == Kind::Bool) {
    if (s == "true") return 1.0;
    if (s == "false") return 0.0;
    return bad;
  }
  if (s == "true" || s == "false") return bad;
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    return bad;
  }
  if (!std::isfinite(v) || v < e.min || v > e.max) return bad;
  if (e.kind == Kind::Integer && v != std::floor(v)) return bad;
  return v;
}

// The keys of one section (or subsection, "slam.orb") into `options`; the first error, if any.
std::optional<ConfigError> applySection(Options& options, const std::string& name, const YAML::Node& node,
                                        const std::string& origin) {
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {  // `? [a, b]: 1` is valid YAML; as<std::string>() would throw
      return ConfigError{origin + ": " + name + ": expected a key name (" + known(name) + "), got " +
                         describe(item.first)};
    }
    const std::string key = item.first.Scalar();
    const std::string sub = name + "." + key;
    if (item.second.IsMap() && !known(sub).empty()) {
      if (auto err = applySection(options, sub, item.second, origin)) return err;
      continue;
    }
    const Entry* entry = nullptr;
    for (const Entry& e : schema()) {
      if (e.section == name && e.key == key) entry = &e;
    }
    if (entry == nullptr) {
      return ConfigError{origin + ": unknown key '" + sub + "'; " + name + " accepts: " + known(name)};
    }
    if (entry->kind == Kind::Text || entry->kind == Kind::Choice) {
      const int choice =
          item.second.IsScalar() && entry->kind == Kind::Choice ? choiceOf(*entry, item.second.Scalar()) : -1;
      const bool fits = item.second.IsScalar() &&
                        (entry->kind == Kind::Text ? item.second.Scalar().size() <= static_cast<std::size_t>(entry->max)
                                                   : choice >= 0);
      if (!fits) {
        return ConfigError{origin + ": " + sub + ": expected " + expected(*entry) + ", got " + describe(item.second)};
      }
      if (entry->kind == Kind::Choice) {
        entry->set(options, choice);
      } else {
        entry->setText(options, item.second.Scalar());
      }
      continue;
    }
    const auto value = convert(*entry, item.second);
    if (const auto* err = std::get_if<std::string>(&value)) return ConfigError{origin + ": " + sub + ": " + *err};
    entry->set(options, std::get<double>(value));
  }
  return std::nullopt;
}

}  // namespace

std::variant<Options, ConfigError> parseConfig(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& ex) {
    return ConfigError{origin + ": not valid YAML at line " + std::to_string(ex.mark.line + 1) + ", column " +
                       std::to_string(ex.mark.column + 1) + ": " + ex.msg};
  }
  Options options;
  if (root.IsNull()) return options;  // an empty file: all defaults
  if (!root.IsMap()) {
    return ConfigError{origin + ": expected a mapping of sections (" + known("") + "), got " + describe(root)};
  }
  for (const auto& section : root) {
    if (!section.first.IsScalar()) {
      return ConfigError{origin + ": expected a section name (" + known("") + "), got " + describe(section.first)};
    }
    const std::string name = section.first.Scalar();
    if (known(name).empty()) {
      return ConfigError{origin + ": unknown section '" + name + "'; expected one of: " + known("")};
    }
    if (!section.second.IsMap()) {
      return ConfigError{origin + ": " + name + ": expected a mapping of keys (" + known(name) + "), got " +
                         describe(section.second)};
    }
    if (auto err = applySection(options, name, section.second, origin)) return *err;
  }
  if (options.slam.orb.fastMinThreshold > options.slam.orb.fastThreshold) {
    return ConfigError{origin + ": slam.orb.fast_min_threshold: expected at most slam.orb.fast_threshold (" +
                       std::to_string(options.slam.orb.fastThreshold) + "), got " +
                       std::to_string(options.slam.orb.fastMinThreshold)};
  }
  return options;
}

std::variant<Options, ConfigError> loadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return ConfigError{path + ": cannot open the configuration file (expected a readable YAML file)"};
  std::stringstream text;
  text << in.rdbuf();
  return parseConfig(text.str(), path);
}

}  // namespace explorb::app
