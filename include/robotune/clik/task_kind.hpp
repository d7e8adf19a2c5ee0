#pragma once
//! The operational task a chain's tool follows, for the CLIK, the numerical IK and the
//! problem file's `task` key.

#include <array>
#include <string>

#include "robotune/choice.hpp"

namespace robotune {

//! Position (3 rows: vx vy vz), position and yaw (4 rows: vx vy vz and the yaw row, see
//! clik/chain_clik.hpp), or the whole pose (6 rows).
enum class TaskKind { kPosition, kPositionYaw, kPose };

template <>
struct ChoiceNames<TaskKind> {
  static constexpr std::array<ChoiceName<TaskKind>, 3> kNames{
      {{TaskKind::kPosition, "position"}, {TaskKind::kPositionYaw, "position_yaw"}, {TaskKind::kPose, "pose"}}};
};

//! Rows of the task: 3, 4 or 6.
inline int task_rows(TaskKind task) {
  return task == TaskKind::kPosition ? 3 : task == TaskKind::kPositionYaw ? 4 : 6;
}
//! "position", "position_yaw" or "pose" (the words problem files use).
inline const char* task_kind_name(TaskKind task) { return choice_name(task); }
//! The TaskKind named by `name`; an Error "task = 'name': expected one of: ..." otherwise.
inline TaskKind parse_task_kind(const std::string& name) { return parse_choice<TaskKind>(name, "task"); }

}  // namespace robotune
