// Multi-object tracking metrics, defined as py-motmetrics defines them:
//   MOTA = 1 - (misses + id switches + false positives) / objects,
//   IDF1 = 2 IDTP / (objects + predictions), IDTP after the one global assignment of truth ids
//          to hypothesis ids that maximises the frames they share (Hungarian).
// Per frame, truth objects and hypotheses are matched by centre distance within a gate; a match
// from the previous frame is kept while it stays inside the gate (as motmetrics does), the rest
// by the Hungarian algorithm. Truth objects flagged don't-care (too small to detect) count
// neither as misses nor, when matched, their hypotheses as false positives.
#pragma once

#include <map>
#include <vector>

#include "core/frames.h"

namespace interceptor::perception {

struct MotObject {
  int id = -1;
  Vec2 center_px = Vec2::Zero();
  double gate_px = 0;  // truth only: the match gate around it
  bool dont_care = false;
};

struct MotSummary {
  long objects = 0, predictions = 0, matches = 0, misses = 0, false_positives = 0, switches = 0, frames = 0;
  double mota = 0, idf1 = 0;
  double switches_per_1000_frames = 0;
};

class MotAccumulator {
 public:
  void Frame(const std::vector<MotObject>& truth, const std::vector<MotObject>& hypotheses);
  // Starts another sequence (another camera): matches do not carry over, ids are kept apart.
  void NewSequence();
  MotSummary Summary() const;

 private:
  std::vector<int> Match(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps) const;
  void CountHypotheses(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps,
                       const std::vector<int>& t_to_h);
  void CountObjects(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps,
                    const std::vector<int>& t_to_h);
  long objects_ = 0, predictions_ = 0, matches_ = 0, misses_ = 0, fps_ = 0, switches_ = 0, frames_ = 0;
  int sequence_ = 0;
  std::map<int, int> last_match_;                 // truth id -> hypothesis id, this sequence
  std::map<int, int> ever_matched_;               // truth id -> last hypothesis id it was matched to
  std::map<std::pair<long, long>, long> shared_;  // (truth key, hyp key) -> frames matched
  std::map<long, long> truth_frames_, hyp_frames_;
};

}  // namespace interceptor::perception
