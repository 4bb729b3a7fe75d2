// The Bus over Cyclone DDS (distributed mode): each process is one node with its own
// participant; the messages of msgs/messages.h travel as the IDL types of
// src/comms/idl/interceptor_msgs.idl, named as ROS 2 names them:
//
//   topic                          type                                        QoS
//   rt/interceptor/uav_state       interceptor_msgs::msg::dds_::UavState_      best effort, keep last
//   rt/interceptor/heartbeat       interceptor_msgs::msg::dds_::Heartbeat_     best effort, keep last, liveliness 0.5 s
//   rt/interceptor/task_assignment interceptor_msgs::msg::dds_::TaskAssignment_ reliable, transient local
//   rt/interceptor/task_status     interceptor_msgs::msg::dds_::TaskStatus_    reliable, transient local
//   rt/interceptor/target_estimate interceptor_msgs::msg::dds_::TargetEstimate_ reliable, keep last
//
// A node writes only its role's topics (the master assignments and its heartbeat, an agent the
// others, a monitor none), as DDS Security's permissions allow them (scripts/fleet-pki.sh).
// Addressing follows the in-process bus: an assignment is for its UAV, an agent's heartbeat for
// the master, the rest for everyone; a node never receives its own messages (its readers ignore
// their own participant's samples: a second master, or a second agent of one vehicle, in another
// process, is heard). A monitor node (the simulator's recorder) receives everything. Delivery is DDS's: `now` only
// stamps what is sent.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "comms/bus.h"
#include "comms/dds_domain.h"
#include "comms/sample_check.h"

namespace interceptor {

struct DdsBusOptions {
  std::shared_ptr<DdsDomain> domain;  // this process's participant; its node is the bus's node
  bool monitor = false;               // receive every message, whoever it is for
  // On a partitioned domain (DdsDomain::partitioned, with DDS Security): the names whose
  // partitions the readers listen to, the fleet's vehicles and "master". This node writes in its
  // own name's partition, which its permissions allow it alone (scripts/fleet-pki.sh).
  std::vector<std::string> fleet;
};

// What went over the bus, per sending node and topic: for the report (rates and bandwidth).
struct TrafficCount {
  long messages = 0;
  long bytes = 0;  // CDR payload bytes (RTPS headers not counted)
};

class DdsBus final : public Bus {
 public:
  explicit DdsBus(const DdsBusOptions& options);
  ~DdsBus() override;
  DdsBus(const DdsBus&) = delete;
  DdsBus& operator=(const DdsBus&) = delete;

  void Register(const std::string& node) override;
  void Publish(const std::string& from, const std::string& to, const Message& msg, double now) override;
  std::vector<Envelope> Receive(const std::string& node, double now) override;

  // The nodes whose heartbeat writers are alive now (lease 0.5 s), and each loss since the last call.
  std::set<std::string> AlivePeers() const;
  std::vector<std::string> TakeLostPeers();
  // The samples Receive refused (sample_check.h), per the sender they named.
  const SampleGate& samples() const;
  // Messages and bytes sent by this node, and (monitor) received from each node, per topic.
  const std::map<std::string, TrafficCount>& sent() const;
  const std::map<std::string, std::map<std::string, TrafficCount>>& received() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The CDR size of a message as DDS serializes it (for the bandwidth figures).
long CdrSize(const Message& msg);
// The topic a message travels on.
const char* TopicOf(const Message& msg);

}  // namespace interceptor
