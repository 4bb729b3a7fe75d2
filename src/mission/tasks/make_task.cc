#include "mission/tasks/explore_grab.h"
#include "mission/tasks/explore_pop.h"
#include "mission/tasks/grab.h"
#include "mission/tasks/grab_standby.h"
#include "mission/tasks/hold.h"
#include "mission/tasks/land.h"
#include "mission/tasks/pop.h"
#include "mission/tasks/takeoff.h"
#include "mission/tasks/task.h"
#include "mission/tasks/track.h"

namespace interceptor {

std::unique_ptr<Task> MakeTask(TaskKind kind) {
  switch (kind) {
    case TaskKind::kTakeoff: return std::make_unique<TakeoffTask>();
    case TaskKind::kExploreGrab: return std::make_unique<ExploreGrabTask>();
    case TaskKind::kTrack: return std::make_unique<TrackTask>();
    case TaskKind::kGrabStandby: return std::make_unique<GrabStandbyTask>();
    case TaskKind::kGrab: return std::make_unique<GrabTask>();
    case TaskKind::kExplorePop: return std::make_unique<ExplorePopTask>();
    case TaskKind::kPop: return std::make_unique<PopTask>();
    case TaskKind::kLand: return std::make_unique<LandTask>();
    case TaskKind::kHold:
    case TaskKind::kIdle: return std::make_unique<HoldTask>(kind);
  }
  return std::make_unique<HoldTask>(TaskKind::kHold);
}

void ApplyVerdict(const BalloonVerdict& v, Knowledge& know) {
  BalloonRecord& b = know.balloons.at(v.index);
  if (v.attempt) ++b.attempts;
  if (v.abandoned) b.abandoned = true;
  if (v.popped) {
    b.popped = b.popped_here = true;
    ++know.popped;
  }
  if (v.found_gone) b.popped = true;
}

}  // namespace interceptor
