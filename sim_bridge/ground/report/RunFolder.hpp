#pragma once
// What a simulated run leaves in its folder, read and checked (the robot writes trajectory.tum,
// pose_graph.g2o, robot.json and timing.json; the simulator ground_truth.tum and sim.json):
//
// | file             | required | read with                     | kept                                         |
// |------------------|----------|-------------------------------|----------------------------------------------|
// | trajectory.tum   | yes      | formats::tum::readTrajectory     | base_link in the robot's map frame           |
// | ground_truth.tum | yes      | formats::tum::readTrajectory     | base_link in the world                       |
// | pose_graph.g2o   | no       | formats::readG2o                | camera poses in map, edges with weights      |
// | robot.json       | no       | json::parse + kRobotFields    | the listed fields, type-checked              |
// | timing.json      | no       | json::parse                   | {"tasks": [...]}: every row, type-checked     |
// | sim.json         | no       | json::parse + kSimFields      | the listed fields, type-checked              |
//
// A listed field may be null (the writers put null for a value they do not have). Every file gets
// a status; a malformed one carries the reader's message (FILE:LINE: what was expected there), a
// missing required one what was expected. A run whose robot or simulator was killed still has a
// folder worth reporting on, so only a missing folder stops the reading.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "drivers/formats/PoseGraph.hpp"
#include "drivers/formats/Tum.hpp"
#include "sim_bridge/ground/report/Json.hpp"

namespace explorb::report {

enum class FileStatus { Ok, Missing, Malformed };
[[nodiscard]] const char* toString(FileStatus s);  // "ok", "missing", "malformed"

struct InputFile {
  std::string name;  // "trajectory.tum", as in the folder
  bool required{false};
  FileStatus status{FileStatus::Missing};
  std::string error;  // Malformed, or Missing and required: FILE[:LINE]: what was expected
};

struct TaskTiming {
  std::string name;
  std::uint64_t budgetMisses{0};  // overruns + skipped
  json::Value row;                // the task's row as read (known fields only)
};

struct RunFolder {
  std::string dir;
  std::vector<formats::tum::StampedPose> estimate;     // trajectory.tum; empty unless ok (or ok with comments only)
  std::vector<formats::tum::StampedPose> groundTruth;  // ground_truth.tum; likewise
  std::optional<formats::PoseGraph> poseGraph;         // pose_graph.g2o when ok
  json::Value robot;                                   // object of the kRobotFields present; null unless ok
  json::Value sim;                                     // object of the kSimFields present; null unless ok
  std::optional<std::vector<TaskTiming>> timing;       // timing.json's tasks when ok
  std::vector<InputFile> files;                        // every input above, in that order

  [[nodiscard]] const InputFile& file(const std::string& name) const;
  // A malformed file, or a required one missing: the report is made, but incomplete (exit 1).
  [[nodiscard]] bool defective() const;
};

// Reads every input of `dir`; the error only when `dir` is not a folder.
[[nodiscard]] std::variant<RunFolder, std::string> readRunFolder(const std::string& dir);

}  // namespace explorb::report
