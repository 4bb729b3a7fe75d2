// The Bus: how agents and the master talk. The in-process implementation delivers in simulated
// time with a configurable latency, loss and partitions (who cannot hear whom, and when); the
// DDS implementation (distributed mode) carries the same messages between processes.
#pragma once

#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "msgs/messages.h"
#include "core/rng.h"

namespace interceptor {

class Bus {
 public:
  virtual ~Bus() = default;
  virtual void Register(const std::string& node) = 0;
  // Sends msg from a node to another (or to all when `to` is empty).
  virtual void Publish(const std::string& from, const std::string& to, const Message& msg, double now) = 0;
  // Everything delivered to `node` by time now, oldest first.
  virtual std::vector<Envelope> Receive(const std::string& node, double now) = 0;
};

struct Partition {
  double from_s = 0, until_s = 1e18;
  std::string node;  // cut off from everyone during [from_s, until_s)
};

struct InProcessBusOptions {
  double latency = 0.02;  // [s]
  double loss = 0.0;      // probability a message is dropped
  std::vector<Partition> partitions;
};

class InProcessBus final : public Bus {
 public:
  InProcessBus(const InProcessBusOptions& options, std::uint64_t seed)
      : options_(options), rng_(Rng(seed).Fork("bus")) {}
  void Register(const std::string& node) override { queues_[node]; }
  void Publish(const std::string& from, const std::string& to, const Message& msg, double now) override;
  std::vector<Envelope> Receive(const std::string& node, double now) override;
  bool CutOff(const std::string& node, double now) const;
  // Traffic counters, per sending node.
  const std::map<std::string, long>& messages_sent() const { return sent_; }
  long dropped() const { return dropped_; }

 private:
  struct Pending {
    double deliver_at;
    Envelope env;
  };
  InProcessBusOptions options_;
  Rng rng_;
  std::map<std::string, std::deque<Pending>> queues_;
  std::map<std::string, long> sent_;
  long dropped_ = 0;
};

}  // namespace interceptor
