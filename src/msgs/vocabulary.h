// The fleet's vocabulary: the tasks a UAV runs and the mission events its agent concludes. The
// mission defines what they mean (src/mission); the messages (msgs/messages.h) carry them, and
// the transports (src/comms) move the messages without reading them. Text forms exist only where
// a value crosses the DDS bus or goes into the run record: ToString and the Parse functions
// below, one pair each, tested by tests/msgs/vocabulary_test.cc for every enumerator.
#pragma once

#include <optional>
#include <string_view>

namespace interceptor {

enum class TaskKind { kIdle, kTakeoff, kExploreGrab, kTrack, kGrabStandby, kGrab, kExplorePop, kPop, kLand, kHold };
inline constexpr TaskKind kLastTaskKind = TaskKind::kHold;

// What an agent concluded: the tasks' verdicts, the agent's own observations, and the status
// reports that carry them to the master and the other agents.
enum class MissionEvent {
  kTaskStarted,  // status: the agent switched task (the status's detail says why)
  kTakeoffDone,
  kBallDetected,
  kPathEstimated,  // the track task's fit of the ball's path is good
  kBallLost,
  kPassMissed,  // a head-on pass went by without the ball in the basket (the grab goes on)
  kGrabMissed,  // the grab gave up after its attempts
  kGrabbed,
  kBallOnGround,
  kBalloonDetected,
  kPopped,
  kPopFailed,
  kPoppedByTeam,
  kPopYielded,  // the balloon a pop flew at is an earlier teammate's claim: left to it
  kBalloonsDone,
  kLanded,
  kMasterLost,
  kMasterBack,
  kPathFitGood,      // the agent's path fit turned good (the record only)
  kPathFit,          // the agent refitted the ball's path (the record only, with the fit's figures)
  kPassGivenUp,      // a head-on pass judged bad a second out and dodged (the grab goes on)
  kVehicleLinkLost,  // the vehicle's state went stale: the agent holds; the master moves its work (kVehicleLinkGrace)
  kVehicleLinkBack,  // fresh again: the task goes on, or the master assigns work that does not clash
};
inline constexpr MissionEvent kLastMissionEvent = MissionEvent::kVehicleLinkBack;

const char* ToString(TaskKind k);
const char* ToString(MissionEvent e);
std::optional<TaskKind> ParseTaskKind(std::string_view text);
std::optional<MissionEvent> ParseMissionEvent(std::string_view text);

}  // namespace interceptor
