#include "comms/bus.h"

namespace interceptor {

bool InProcessBus::CutOff(const std::string& node, double now) const {
  for (const Partition& p : options_.partitions)
    if (p.node == node && now >= p.from_s && now < p.until_s) return true;
  return false;
}

void InProcessBus::Publish(const std::string& from, const std::string& to, const Message& msg, double now) {
  ++sent_[from];
  for (auto& [node, q] : queues_) {
    if (node == from || (!to.empty() && node != to)) continue;
    if (CutOff(from, now) || CutOff(node, now) || (options_.loss > 0 && rng_.Bernoulli(options_.loss))) {
      ++dropped_;
      continue;
    }
    q.push_back({now + options_.latency, Envelope{from, to, now, msg}});
  }
}

std::vector<Envelope> InProcessBus::Receive(const std::string& node, double now) {
  std::vector<Envelope> out;
  auto it = queues_.find(node);
  if (it == queues_.end()) return out;
  auto& q = it->second;
  while (!q.empty() && q.front().deliver_at <= now + 1e-9) {
    out.push_back(std::move(q.front().env));
    q.pop_front();
  }
  return out;
}

}  // namespace interceptor
