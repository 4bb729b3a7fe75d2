#include "app/palette.h"

#include <array>

namespace interceptor {

Rgb TaskColor(TaskKind k) {
  switch (k) {
    case TaskKind::kIdle: return {0.60, 0.60, 0.60};
    case TaskKind::kTakeoff: return {0.55, 0.35, 0.75};
    case TaskKind::kExploreGrab: return {0.35, 0.70, 0.90};
    case TaskKind::kTrack: return {0.00, 0.45, 0.70};
    case TaskKind::kGrabStandby: return {0.80, 0.60, 0.70};
    case TaskKind::kGrab: return {0.84, 0.15, 0.16};
    case TaskKind::kExplorePop: return {0.94, 0.89, 0.26};
    case TaskKind::kPop: return {0.90, 0.60, 0.00};
    case TaskKind::kLand: return {0.00, 0.62, 0.45};
    case TaskKind::kHold: return {0.30, 0.30, 0.30};
  }
  return {0, 0, 0};
}

Rgb VehicleColor(std::size_t index) {
  static constexpr std::array<Rgb, 7> kOkabeIto = {Rgb{0.00, 0.45, 0.70}, Rgb{0.90, 0.60, 0.00}, Rgb{0.00, 0.62, 0.45},
                                                   Rgb{0.80, 0.47, 0.65}, Rgb{0.34, 0.71, 0.91}, Rgb{0.84, 0.37, 0.00},
                                                   Rgb{0.94, 0.89, 0.26}};
  return kOkabeIto[index % kOkabeIto.size()];
}

}  // namespace interceptor
