#include "sim_bridge/ground/report/RunFolder.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string_view>

#include "drivers/formats/G2o.hpp"

namespace explorb::report {
namespace {

namespace fs = std::filesystem;

enum class Kind { String, Count, Amount, Bool };  // Amount: a finite number >= 0

struct FieldSpec {
  const char* key;
  Kind kind;
};

// robot.json's fields the report copies (the onboard binary's run summary).
constexpr FieldSpec kRobotFields[] = {
    {"end_reason", Kind::String},           {"keyframes", Kind::Count},         {"map_points", Kind::Count},
    {"loop_closures", Kind::Count},         {"relocalisations", Kind::Count},   {"frames", Kind::Count},
    {"frames_lost", Kind::Count},           {"frames_dropped", Kind::Count},    {"waypoints_reached", Kind::Count},
    {"waypoints_skipped", Kind::Count},     {"distance_m", Kind::Amount},       {"sim_time_s", Kind::Amount},
    {"wall_time_s", Kind::Amount},          {"tracking_lost_ever", Kind::Bool}, {"frames_coasted", Kind::Count},
    {"visual_poses_rejected", Kind::Count}, {"keyframes_bridged", Kind::Count},
};
// sim.json's (the simulator's run summary).
constexpr FieldSpec kSimFields[] = {
    {"world", Kind::String},      {"collisions", Kind::Count},
    {"sim_time_s", Kind::Amount}, {"wall_time_s", Kind::Amount},
    {"rtf", Kind::Amount},        {"end_reason", Kind::String},
    {"distance_m", Kind::Amount}, {"robot_lost_at_s", Kind::Amount},
};
// One row of timing.json's "tasks" (the robot's rate groups and work queues). Required: name,
// overruns, skipped (what budget_misses is made of).
constexpr FieldSpec kTaskFields[] = {
    {"name", Kind::String},      {"worker", Kind::String},         {"runs", Kind::Count},
    {"budget_ms", Kind::Amount}, {"mean_ms", Kind::Amount},        {"p50_ms", Kind::Amount},
    {"p99_ms", Kind::Amount},    {"max_ms", Kind::Amount},         {"overruns", Kind::Count},
    {"skipped", Kind::Count},    {"deadline_misses", Kind::Count}, {"jitter_p99_ms", Kind::Amount},
};
constexpr const char* kRequiredTaskFields[] = {"name", "overruns", "skipped"};

const char* expected(Kind k) {
  switch (k) {
    case Kind::String:
      return "a string";
    case Kind::Count:
      return "a non-negative integer";
    case Kind::Amount:
      return "a non-negative number";
    case Kind::Bool:
      return "true or false";
  }
  return "a value";
}

bool fits(const json::Value& v, Kind k) {
  constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53
  switch (k) {
    case Kind::String:
      return v.isString();
    case Kind::Count:
      return v.isNumber() && v.asNumber() >= 0 && v.asNumber() <= kMaxExactInteger &&
             std::floor(v.asNumber()) == v.asNumber();
    case Kind::Amount:
      return v.isNumber() && v.asNumber() >= 0;
    case Kind::Bool:
      return v.isBool();
  }
  return false;
}

std::string at(const std::string& path, const json::Value& v, const std::string& what) {
  return path + ":" + std::to_string(v.line()) + ": " + what;
}

// The fields of `specs` present in `object`, type-checked, in the specs' order; `context` prefixes
// the field's name in messages ("tasks[2]."). Empty error on success.
template <std::size_t N>
std::string pick(const json::Value& object, const FieldSpec (&specs)[N], const std::string& path,
                 const std::string& context, json::Value& out) {
  out = json::Value::object();
  for (const FieldSpec& s : specs) {
    const json::Value* v = object.find(s.key);
    if (v == nullptr) continue;
    if (!v->isNull() && !fits(*v, s.kind)) {  // null: the writer had no finite value (copied as null)
      return at(path, *v, context + s.key + ": expected " + expected(s.kind) + ", got " + v->describe());
    }
    out.set(s.key, *v);
  }
  return {};
}

// The whole file as text; false when it cannot be read (the message in `error`).
bool slurp(const fs::path& file, std::string& text, std::string& error) {
  std::error_code ec;
  std::FILE* f = fs::is_directory(file, ec) ? nullptr : std::fopen(file.c_str(), "rb");
  if (f == nullptr) {
    error = file.string() + ": cannot read (expected a file)";
    return false;
  }
  text.clear();
  char buf[1 << 16];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) error = file.string() + ": read error";
  return !bad;
}

// True when every line is blank or a '#' comment (the TUM files' rule).
bool onlyComments(const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = std::string_view(text).substr(start, end - start);
    const std::string_view data = line.substr(0, line.find('#'));
    if (data.find_first_not_of(" \t\r") != std::string_view::npos) return false;
    start = end + 1;
  }
  return true;
}

std::variant<json::Value, std::string> readObject(const fs::path& file) {
  std::string text, error;
  if (!slurp(file, text, error)) return error;
  auto parsed = json::parse(text, file.string());
  if (auto* e = std::get_if<std::string>(&parsed)) return *e;
  json::Value& root = std::get<json::Value>(parsed);
  if (!root.isObject()) return at(file.string(), root, "expected a JSON object at the top, got " + root.describe());
  return std::move(root);
}

template <std::size_t N>
std::string readSummary(const fs::path& file, const FieldSpec (&specs)[N], json::Value& out) {
  auto root = readObject(file);
  if (auto* e = std::get_if<std::string>(&root)) return *e;
  return pick(std::get<json::Value>(root), specs, file.string(), "", out);
}

std::string readTiming(const fs::path& file, std::vector<TaskTiming>& out) {
  auto read = readObject(file);
  if (auto* e = std::get_if<std::string>(&read)) return *e;
  const json::Value& root = std::get<json::Value>(read);
  const std::string path = file.string();
  const json::Value* tasks = root.find("tasks");
  if (tasks == nullptr)
    return at(path, root,
              "no \"tasks\" (expected {\"tasks\": [{\"name\": ..., \"overruns\": N, \"skipped\": N, ...}]})");
  if (!tasks->isArray()) return at(path, *tasks, "tasks: expected an array of task objects, got " + tasks->describe());
  for (std::size_t i = 0; i < tasks->items().size(); ++i) {
    const json::Value& t = tasks->items()[i];
    const std::string context = "tasks[" + std::to_string(i) + "].";
    if (!t.isObject())
      return at(path, t, context.substr(0, context.size() - 1) + ": expected a task object, got " + t.describe());
    TaskTiming task;
    if (std::string e = pick(t, kTaskFields, path, context, task.row); !e.empty()) return e;
    for (const char* key : kRequiredTaskFields) {
      const json::Value* v = task.row.find(key);
      if (v == nullptr || v->isNull()) {
        return at(path, t, context + key + " is missing (expected every task to have name, overruns and skipped)");
      }
    }
    task.name = task.row.find("name")->asString();
    for (const TaskTiming& other : out) {
      if (other.name == task.name)
        return at(path, t, context + "name: task \"" + task.name + "\" appears twice (expected one row per task)");
    }
    task.budgetMisses = static_cast<std::uint64_t>(task.row.find("overruns")->asNumber()) +
                        static_cast<std::uint64_t>(task.row.find("skipped")->asNumber());
    out.push_back(std::move(task));
  }
  return {};
}

std::string readGraph(const fs::path& file, std::optional<formats::PoseGraph>& out) {
  std::string text, error;
  if (!slurp(file, text, error)) return error;
  std::istringstream in(text);
  auto read = formats::readG2o(in, file.string());
  if (auto* e = std::get_if<std::string>(&read)) return *e;
  out = std::move(std::get<formats::PoseGraph>(read));
  return {};
}

}  // namespace

const char* toString(FileStatus s) {
  switch (s) {
    case FileStatus::Ok:
      return "ok";
    case FileStatus::Missing:
      return "missing";
    case FileStatus::Malformed:
      return "malformed";
  }
  return "?";
}

const InputFile& RunFolder::file(const std::string& name) const {
  for (const InputFile& f : files) {
    if (f.name == name) return f;
  }
  assert(false && "not an input of the run folder");
  return files.front();
}

bool RunFolder::defective() const {
  for (const InputFile& f : files) {
    if (f.status == FileStatus::Malformed || (f.required && f.status == FileStatus::Missing)) return true;
  }
  return false;
}

std::variant<RunFolder, std::string> readRunFolder(const std::string& dir) {
  RunFolder run;
  run.dir = dir;
  const fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec))
    return dir + ": not a folder (expected the run folder holding trajectory.tum and ground_truth.tum)";

  // Each reader fills its part of `run` and returns an error text or empty.
  struct Input {
    const char* name;
    bool required;
    const char* what;  // for the "missing" message of a required file
    std::function<std::string(const fs::path&)> read;
  };
  // A trajectory of comments only is well formed: a robot that never tracked writes one.
  const auto trajectory = [](std::vector<formats::tum::StampedPose>& out) {
    return [&out](const fs::path& p) -> std::string {
      std::string text, error;
      if (!slurp(p, text, error)) return error;
      if (onlyComments(text)) return {};
      auto t = formats::tum::readTrajectory(p.string());
      if (auto* e = std::get_if<std::string>(&t)) return *e;
      out = std::move(std::get<0>(t));
      return {};
    };
  };
  const Input inputs[] = {
      {"trajectory.tum", true, "the robot's trajectory estimate, TUM format \"t x y z qx qy qz qw\"",
       trajectory(run.estimate)},
      {"ground_truth.tum", true, "the simulator's ground truth, TUM format \"t x y z qx qy qz qw\"",
       trajectory(run.groundTruth)},
      {"pose_graph.g2o", false, "", [&](const fs::path& p) { return readGraph(p, run.poseGraph); }},
      {"robot.json", false, "", [&](const fs::path& p) { return readSummary(p, kRobotFields, run.robot); }},
      {"timing.json", false, "",
       [&](const fs::path& p) {
         std::vector<TaskTiming> tasks;
         std::string e = readTiming(p, tasks);
         if (e.empty()) run.timing = std::move(tasks);
         return e;
       }},
      {"sim.json", false, "", [&](const fs::path& p) { return readSummary(p, kSimFields, run.sim); }},
  };
  for (const Input& input : inputs) {
    const fs::path path = root / input.name;
    InputFile f{input.name, input.required, FileStatus::Ok, {}};
    if (!fs::exists(path, ec)) {
      f.status = FileStatus::Missing;
      if (input.required) f.error = path.string() + ": missing (expected " + input.what + ")";
    } else if (std::string e = input.read(path); !e.empty()) {
      f.status = FileStatus::Malformed;
      f.error = std::move(e);
    }
    run.files.push_back(std::move(f));
  }
  // What a malformed file filled in before its error is not kept (readTrajectory and readG2o
  // fill nothing on failure).
  if (run.file("robot.json").status != FileStatus::Ok) run.robot = json::Value();
  if (run.file("sim.json").status != FileStatus::Ok) run.sim = json::Value();
  return run;
}

}  // namespace explorb::report
