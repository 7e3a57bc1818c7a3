#pragma once
// What drives the base to a goal on the mission's own grids, planner and tracker: the recovery
// (Recovery.hpp) detours through it without knowing which mission it interrupts.
#include "firmware_app/mapping/Types.hpp"

namespace explorb::navigation {

class GoalDriver {
 public:
  // One control cycle towards `goal` from `pose` with the latest scan. `arrived`: within the goal
  // tolerance (the command is then zero); a goal without a path gives zero too (`arrived` false).
  [[nodiscard]] virtual mapping::Velocity driveTo(double t_s, const mapping::Pose2& pose, const mapping::Scan& scan,
                                                  mapping::Point goal, bool& arrived) = 0;

 protected:
  GoalDriver() = default;
  GoalDriver(const GoalDriver&) = default;
  GoalDriver& operator=(const GoalDriver&) = default;
  ~GoalDriver() = default;
};

}  // namespace explorb::navigation
