// One palette for the tasks and one for the vehicles, for every view of a run (the MCAP scene;
// tests/app/palette_test.cc keeps the colours distinct).
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "core/detections.h"
#include "msgs/vocabulary.h"

namespace interceptor {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0-1
};

// Each task its own colour; idle and hold greys.
Rgb TaskColor(TaskKind k);
// The vehicles in scenario order, from a qualitative palette (Okabe-Ito, readable by the colour-blind).
Rgb VehicleColor(std::size_t index);

// One colour per kind of target (the ball, a UAV, a balloon, the landing pad), for the scene and
// the image annotations alike.
Rgb ClassColor(DetectionClass c);
// "#rrggbb", for the report's page and its replay.
std::string Hex(const Rgb& c);

// What a view marks an event of events.jsonl as: the capture, a pop, a fault (a vehicle dead,
// a link or camera lost), a safety event (collision, crash, breach, net contact, a dropped ball),
// or nothing (detections, fits, allocations, task switches).
enum class EventMark { kNone, kCapture, kPop, kFault, kSafety };
EventMark EventMarkOf(const std::string& kind);
Rgb MarkColor(EventMark m);
// The event as one line for people: its kind, then its other fields as key=value.
std::string EventText(const nlohmann::json& event);

}  // namespace interceptor
