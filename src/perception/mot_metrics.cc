#include "perception/mot_metrics.h"

#include <algorithm>

#include "perception/assignment.h"

namespace interceptor::perception {

namespace {
constexpr long kSequenceStride = 1000000;  // keys: sequence * stride + id
}  // namespace

void MotAccumulator::NewSequence() {
  ++sequence_;
  last_match_.clear();
  ever_matched_.clear();
}

void MotAccumulator::Frame(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps) {
  ++frames_;
  const std::vector<int> t_to_h = Match(truth, hyps);
  CountHypotheses(truth, hyps, t_to_h);
  CountObjects(truth, hyps, t_to_h);
}

// Each truth object's hypothesis (-1: none): last frame's matches that are still inside the
// gate, then the rest by the minimum total distance.
std::vector<int> MotAccumulator::Match(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps) const {
  const size_t nt = truth.size(), nh = hyps.size();
  std::vector<int> t_to_h(nt, -1);
  std::vector<char> h_taken(nh, 0);
  const auto dist = [&](size_t i, size_t j) { return (truth[i].center_px - hyps[j].center_px).norm(); };
  for (size_t i = 0; i < nt; ++i) {
    const auto it = last_match_.find(truth[i].id);
    if (it == last_match_.end()) continue;
    for (size_t j = 0; j < nh; ++j)
      if (!h_taken[j] && hyps[j].id == it->second && dist(i, j) <= truth[i].gate_px) {
        t_to_h[i] = static_cast<int>(j);
        h_taken[j] = 1;
      }
  }
  std::vector<size_t> ti, hj;
  for (size_t i = 0; i < nt; ++i)
    if (t_to_h[i] < 0) ti.push_back(i);
  for (size_t j = 0; j < nh; ++j)
    if (!h_taken[j]) hj.push_back(j);
  std::vector<double> cost(ti.size() * hj.size(), kGatedCost);
  for (size_t a = 0; a < ti.size(); ++a)
    for (size_t b = 0; b < hj.size(); ++b) {
      const double d = dist(ti[a], hj[b]);
      if (d <= truth[ti[a]].gate_px) cost[a * hj.size() + b] = d;
    }
  const std::vector<int> m = SolveAssignment(cost, static_cast<int>(ti.size()), static_cast<int>(hj.size()));
  for (size_t a = 0; a < ti.size(); ++a) {
    const int b = m[a];
    if (b < 0 || cost[a * hj.size() + static_cast<size_t>(b)] >= kGatedCost) continue;
    t_to_h[ti[a]] = static_cast<int>(hj[static_cast<size_t>(b)]);
  }
  return t_to_h;
}

// Predictions and false positives; a hypothesis on a don't-care object counts for nothing.
void MotAccumulator::CountHypotheses(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps,
                                     const std::vector<int>& t_to_h) {
  const long seq = static_cast<long>(sequence_) * kSequenceStride;
  for (size_t j = 0; j < hyps.size(); ++j) {
    bool matched = false, on_dont_care = false;
    for (size_t i = 0; i < truth.size(); ++i)
      if (t_to_h[i] == static_cast<int>(j)) matched = true, on_dont_care = on_dont_care || truth[i].dont_care;
    if (on_dont_care) continue;
    ++predictions_;
    ++hyp_frames_[seq + hyps[j].id];
    if (!matched) ++fps_;
  }
}

// Objects, misses, matches, identity switches and the shared frames of each truth/hypothesis pair.
void MotAccumulator::CountObjects(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps,
                                  const std::vector<int>& t_to_h) {
  const long seq = static_cast<long>(sequence_) * kSequenceStride;
  std::map<int, int> now;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth[i].dont_care) continue;
    ++objects_;
    ++truth_frames_[seq + truth[i].id];
    if (t_to_h[i] < 0) {
      ++misses_;
      continue;
    }
    ++matches_;
    const int h = hyps[static_cast<size_t>(t_to_h[i])].id;
    now[truth[i].id] = h;
    const auto prev = ever_matched_.find(truth[i].id);
    if (prev != ever_matched_.end() && prev->second != h) ++switches_;
    ever_matched_[truth[i].id] = h;
    ++shared_[{seq + truth[i].id, seq + h}];
  }
  last_match_ = now;
}

MotSummary MotAccumulator::Summary() const {
  MotSummary s;
  s.objects = objects_, s.predictions = predictions_, s.matches = matches_, s.misses = misses_;
  s.false_positives = fps_, s.switches = switches_, s.frames = frames_;
  s.mota = objects_ > 0 ? 1.0 - static_cast<double>(misses_ + switches_ + fps_) / static_cast<double>(objects_) : 0;
  s.switches_per_1000_frames = frames_ > 0 ? 1000.0 * static_cast<double>(switches_) / static_cast<double>(frames_) : 0;
  // IDF1: the global truth-hypothesis assignment maximising shared frames.
  std::vector<long> tk, hk;
  for (const auto& [k, n] : truth_frames_) tk.push_back(k);
  for (const auto& [k, n] : hyp_frames_) hk.push_back(k);
  std::vector<double> cost(tk.size() * hk.size(), 0);
  for (size_t a = 0; a < tk.size(); ++a)
    for (size_t b = 0; b < hk.size(); ++b) {
      const auto it = shared_.find({tk[a], hk[b]});
      cost[a * hk.size() + b] = it == shared_.end() ? 0 : -static_cast<double>(it->second);
    }
  const std::vector<int> m = SolveAssignment(cost, static_cast<int>(tk.size()), static_cast<int>(hk.size()));
  double idtp = 0;
  for (size_t a = 0; a < tk.size(); ++a)
    if (m[a] >= 0) idtp -= cost[a * hk.size() + static_cast<size_t>(m[a])];
  const double denom = static_cast<double>(objects_ + predictions_);
  s.idf1 = denom > 0 ? 2 * idtp / denom : 0;
  return s;
}

}  // namespace interceptor::perception
