#include "msgs/vocabulary.h"

namespace interceptor {

const char* ToString(TaskKind k) {
  switch (k) {
    case TaskKind::kIdle: return "idle";
    case TaskKind::kTakeoff: return "takeoff";
    case TaskKind::kExploreGrab: return "explore_grab";
    case TaskKind::kTrack: return "track";
    case TaskKind::kGrabStandby: return "grab_standby";
    case TaskKind::kGrab: return "grab";
    case TaskKind::kExplorePop: return "explore_pop";
    case TaskKind::kPop: return "pop";
    case TaskKind::kLand: return "land";
    case TaskKind::kHold: return "hold";
  }
  return "?";
}

const char* ToString(MissionEvent e) {
  switch (e) {
    case MissionEvent::kTaskStarted: return "task_started";
    case MissionEvent::kTakeoffDone: return "takeoff_done";
    case MissionEvent::kBallDetected: return "ball_detected";
    case MissionEvent::kPathEstimated: return "path_estimated";
    case MissionEvent::kBallLost: return "ball_lost";
    case MissionEvent::kPassMissed: return "pass_missed";
    case MissionEvent::kPassGivenUp: return "pass_given_up";
    case MissionEvent::kVehicleLinkLost: return "vehicle_link_lost";
    case MissionEvent::kVehicleLinkBack: return "vehicle_link_back";
    case MissionEvent::kGrabMissed: return "grab_missed";
    case MissionEvent::kGrabbed: return "grabbed";
    case MissionEvent::kBallOnGround: return "ball_on_ground";
    case MissionEvent::kBalloonDetected: return "balloon_detected";
    case MissionEvent::kPopped: return "popped";
    case MissionEvent::kPopFailed: return "pop_failed";
    case MissionEvent::kPoppedByTeam: return "popped_by_team";
    case MissionEvent::kPopYielded: return "pop_yielded";
    case MissionEvent::kBalloonsDone: return "balloons_done";
    case MissionEvent::kLanded: return "landed";
    case MissionEvent::kMasterLost: return "master_lost";
    case MissionEvent::kMasterBack: return "master_back";
    case MissionEvent::kPathFitGood: return "path_fit_good";
    case MissionEvent::kPathFit: return "path_fit";
  }
  return "?";
}

namespace {
template <typename E>
std::optional<E> ParseEnum(std::string_view text, E last) {
  for (int i = 0; i <= static_cast<int>(last); ++i)
    if (text == ToString(static_cast<E>(i))) return static_cast<E>(i);
  return std::nullopt;
}
}  // namespace

std::optional<TaskKind> ParseTaskKind(std::string_view text) { return ParseEnum(text, kLastTaskKind); }
std::optional<MissionEvent> ParseMissionEvent(std::string_view text) { return ParseEnum(text, kLastMissionEvent); }

}  // namespace interceptor
