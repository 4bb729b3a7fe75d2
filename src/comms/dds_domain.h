// One process's presence on a DDS domain: its participant, shared by the bus and the simulator
// link (one participant per process keeps within Cyclone's per-host participant indices).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace interceptor {

class DdsDomain {
 public:
  // domain -1: the one the CYCLONEDDS_URI configuration names (0 without one). partitioned: the
  // fleet's topics are written in a partition named by the writing node and read in the fleet's
  // partitions (DDS Security's permissions then bind each name to its identity: DdsBus).
  DdsDomain(int domain, const std::string& node, bool partitioned = false);
  ~DdsDomain();
  DdsDomain(const DdsDomain&) = delete;
  DdsDomain& operator=(const DdsDomain&) = delete;
  std::int32_t participant() const { return participant_; }
  const std::string& node() const { return node_; }
  bool partitioned() const { return partitioned_; }

 private:
  bool partitioned_ = false;
  std::int32_t participant_ = 0;
  std::string node_;
};

}  // namespace interceptor
