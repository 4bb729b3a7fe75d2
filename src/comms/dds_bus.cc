#include "comms/dds_bus.h"

#include <algorithm>
#include <stdexcept>

#include "comms/dds_convert.h"
#include "comms/dds_util.h"

namespace interceptor {

namespace {

constexpr double kLivelinessLease = 0.5;  // [s]
constexpr int kStatusDepth = 8;           // a writer's statuses kept for a late joiner (a restarted master)
constexpr int kAssignmentDepth = 16;
constexpr int kReaderDepth = 64;  // keyless topics: every writer's samples share the reader's history
// The keep-all readers' bound: far above what the fleet sends between two takes (statuses and
// assignments come by events), so that only a flood meets it.
constexpr int kKeepAllBound = 1024;

const char* kUavStateTopic = "rt/interceptor/uav_state";
const char* kHeartbeatTopic = "rt/interceptor/heartbeat";
const char* kAssignmentTopic = "rt/interceptor/task_assignment";
const char* kStatusTopic = "rt/interceptor/task_status";
const char* kEstimateTopic = "rt/interceptor/target_estimate";

// Who a message is for, as the in-process bus addresses it (a task status goes to everyone: the
// other agents act on it when the master is lost).
std::string AddresseeOf(const Message& m) {
  if (const auto* a = std::get_if<TaskAssignmentMsg>(&m)) return a->uav;
  if (const auto* h = std::get_if<HeartbeatMsg>(&m); h && h->sender != "master") return "master";
  return "";
}

// The topics a node writes, by its role (what scripts/fleet-pki.sh's permissions allow it): the
// master its assignments and heartbeat, an agent the rest; a monitor only listens. A node creates
// no writer beyond these, so that DDS Security's write access control lets it join.
bool Writes(const std::string& node, bool monitor, const char* topic) {
  if (monitor) return false;
  const std::string t = topic;
  if (node == "master") return t == kAssignmentTopic || t == kHeartbeatTopic;
  return t != kAssignmentTopic;
}

}  // namespace

const char* TopicOf(const Message& msg) {
  return std::visit(
      [](const auto& m) -> const char* {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, UavStateMsg>) return kUavStateTopic;
        if constexpr (std::is_same_v<T, HeartbeatMsg>) return kHeartbeatTopic;
        if constexpr (std::is_same_v<T, TaskAssignmentMsg>) return kAssignmentTopic;
        if constexpr (std::is_same_v<T, TaskStatusMsg>) return kStatusTopic;
        if constexpr (std::is_same_v<T, TargetEstimateMsg>) return kEstimateTopic;
      },
      msg);
}

long CdrSize(const Message& msg) {
  dds::CdrCounter c;
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, UavStateMsg>) c.String(m.uav).Doubles(1 + 3 + 3 + 1).Int32(1).Bytes(1);
        if constexpr (std::is_same_v<T, HeartbeatMsg>) c.String(m.sender).Doubles(2);
        if constexpr (std::is_same_v<T, TaskAssignmentMsg>)
          c.String(m.uav).Int32(1).Bytes(1).Doubles(3).String(m.reason).Doubles(2);
        if constexpr (std::is_same_v<T, TaskStatusMsg>)
          c.String(m.uav)
              .Bytes(1)
              .Int32(1)
              .String(ToString(m.event))
              .Int32(1)
              .Doubles(1)
              .String(m.detail)
              .Doubles(3)
              .Bytes(4);
        if constexpr (std::is_same_v<T, TargetEstimateMsg>)
          c.String(m.sender).Doubles(7).Bytes(1).Int32(1).Doubles(3 + 6);
      },
      msg);
  return c.size();
}

struct DdsBus::Impl {
  DdsBusOptions o;
  std::shared_ptr<DdsDomain> domain;
  dds_entity_t participant = 0;
  std::string node;
  struct Channel {
    dds::Entity topic, writer, reader;
  };
  dds::PeerLiveliness liveliness;  // before the readers: their listeners call it until they are gone
  // Partitioned: the publisher in this node's partition and the subscriber in the fleet's;
  // otherwise the participant itself, in the default partition.
  dds::Entity publisher, subscriber;
  dds_entity_t WriterParent() const { return publisher.get() > 0 ? publisher.get() : participant; }
  dds_entity_t ReaderParent() const { return subscriber.get() > 0 ? subscriber.get() : participant; }
  Channel state, heartbeat, assignment, status, estimate;
  std::map<std::string, TrafficCount> sent;
  std::map<std::string, std::map<std::string, TrafficCount>> received;

  Channel Make(const dds_topic_descriptor_t* desc, const char* name, dds::QosSpec writer_q, dds::QosSpec reader_q,
               dds_listener_t* reader_listener = nullptr) {
    Channel c;
    c.topic = dds::Entity(dds::Check(dds_create_topic(participant, desc, name, nullptr, nullptr), name));
    writer_q.node = node;
    if (Writes(node, o.monitor, name))
      c.writer = dds::Entity(
          dds::Check(dds_create_writer(WriterParent(), c.topic.get(), dds::MakeQos(writer_q).get(), nullptr), name));
    const dds::QosPtr rq = dds::MakeQos(reader_q);
    dds_qset_ignorelocal(rq.get(), DDS_IGNORELOCAL_PARTICIPANT);
    c.reader =
        dds::Entity(dds::Check(dds_create_reader(ReaderParent(), c.topic.get(), rq.get(), reader_listener), name));
    return c;
  }

  // The writer of each message's topic.
  dds_entity_t WriterFor(const UavStateMsg&) const { return state.writer.get(); }
  dds_entity_t WriterFor(const HeartbeatMsg&) const { return heartbeat.writer.get(); }
  dds_entity_t WriterFor(const TaskAssignmentMsg&) const { return assignment.writer.get(); }
  dds_entity_t WriterFor(const TaskStatusMsg&) const { return status.writer.get(); }
  dds_entity_t WriterFor(const TargetEstimateMsg&) const { return estimate.writer.get(); }

  SampleGate gate;  // what Receive refused

  void Count(const std::string& from, const Message& m) {
    TrafficCount& t = received[from][TopicOf(m)];
    ++t.messages;
    t.bytes += CdrSize(m);
  }
};

DdsBus::DdsBus(const DdsBusOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  i.o = options;
  if (!options.domain) throw std::invalid_argument("DdsBus: no domain");
  i.domain = options.domain;
  i.participant = options.domain->participant();
  i.node = options.domain->node();
  if (options.domain->partitioned()) {
    if (options.fleet.empty()) throw std::invalid_argument("DdsBus: a partitioned domain needs the fleet's names");
    i.publisher = dds::Entity(dds::CreatePublisher(i.participant, {i.node}));
    i.subscriber = dds::Entity(dds::CreateSubscriber(i.participant, options.fleet));
  }
  const dds::QosSpec best_effort{false, false, 1, 0, ""};
  const dds::QosSpec best_effort_reader{false, false, kReaderDepth, 0, ""};
  const dds::QosSpec alive{false, false, 1, kLivelinessLease, ""};
  const dds::QosSpec reliable{true, false, 1, 0, ""};
  const dds::QosSpec reliable_reader{true, false, kReaderDepth, 0, ""};
  const dds::QosSpec latched_status{true, true, kStatusDepth, 0, ""};
  const dds::QosSpec latched_assignment{true, true, kAssignmentDepth, 0, ""};
  const dds::QosSpec latched_reader{true, true, 0, 0, "", kKeepAllBound};
  dds_listener_t* listener = dds_create_listener(nullptr);
  i.liveliness.Attach(listener);
  i.state = i.Make(&interceptor_msgs_msg_dds__UavState__desc, kUavStateTopic, best_effort, best_effort_reader);
  i.heartbeat =
      i.Make(&interceptor_msgs_msg_dds__Heartbeat__desc, kHeartbeatTopic, alive, best_effort_reader, listener);
  i.assignment =
      i.Make(&interceptor_msgs_msg_dds__TaskAssignment__desc, kAssignmentTopic, latched_assignment, latched_reader);
  i.status = i.Make(&interceptor_msgs_msg_dds__TaskStatus__desc, kStatusTopic, latched_status, latched_reader);
  i.estimate = i.Make(&interceptor_msgs_msg_dds__TargetEstimate__desc, kEstimateTopic, reliable, reliable_reader);
  dds_delete_listener(listener);
}

DdsBus::~DdsBus() = default;

void DdsBus::Register(const std::string& node) {
  if (node != impl_->node && !impl_->o.monitor)
    throw std::invalid_argument("DdsBus: this process is node " + impl_->node + ", not " + node);
}

void DdsBus::Publish(const std::string& /*from*/, const std::string& /*to*/, const Message& msg, double /*now*/) {
  Impl& i = *impl_;
  const char* topic = TopicOf(msg);
  TrafficCount& t = i.sent[topic];
  ++t.messages;
  t.bytes += CdrSize(msg);
  std::visit(
      [&](const auto& m) {
        const dds_entity_t w = i.WriterFor(m);
        if (w <= 0) throw std::logic_error("DdsBus: node " + i.node + " does not publish on " + topic);
        dds::Holder h;
        const auto s = dds::ToDds(m, h);
        dds::Check(dds_write(w, &s), topic);
      },
      msg);
}

std::vector<Envelope> DdsBus::Receive(const std::string& node, double /*now*/) {
  Impl& i = *impl_;
  std::vector<Envelope> out;
  const auto add = [&](std::string from, Message m, double stamp) {
    std::string to = AddresseeOf(m);
    if (!i.o.monitor && !to.empty() && to != node) return;
    if (i.o.monitor) i.Count(from, m);
    out.push_back(Envelope{std::move(from), std::move(to), stamp, std::move(m)});
  };
  // Each sample checked before it is used (after its conversion's own check of its enumerators),
  // then its sender: the participant that owns the name it claims (PeerLiveliness::Owns). A
  // refused one is counted for the sender it names.
  const auto admit = [&](const std::string& from, const auto& m, std::optional<SampleFault> fault,
                         const dds::Entity& reader, const dds_sample_info_t& info) {
    if (!fault) fault = CheckMessage(m);
    if (!fault && !i.liveliness.Owns(reader.get(), info.publication_handle, from)) fault = SampleFault::kNotOwner;
    if (i.gate.Admit(from, fault)) add(from, m, m.stamp);
  };
  dds::TakeEach<interceptor_msgs_msg_dds__UavState_>(i.state.reader.get(), [&](const auto& s, const auto& info) {
    const UavStateMsg m = dds::FromDds(s);
    admit(m.uav, m, std::nullopt, i.state.reader, info);
  });
  dds::TakeEach<interceptor_msgs_msg_dds__Heartbeat_>(i.heartbeat.reader.get(), [&](const auto& s, const auto& info) {
    const HeartbeatMsg m = dds::FromDds(s);
    admit(m.sender, m, std::nullopt, i.heartbeat.reader, info);
  });
  dds::TakeEach<interceptor_msgs_msg_dds__TaskAssignment_>(
      i.assignment.reader.get(), [&](const auto& s, const auto& info) {
        const auto c = dds::FromDds(s);
        admit("master", c.value, c.fault, i.assignment.reader, info);
      });
  dds::TakeEach<interceptor_msgs_msg_dds__TaskStatus_>(i.status.reader.get(), [&](const auto& s, const auto& info) {
    const auto c = dds::FromDds(s);
    admit(c.value.uav, c.value, c.fault, i.status.reader, info);
  });
  dds::TakeEach<interceptor_msgs_msg_dds__TargetEstimate_>(i.estimate.reader.get(),
                                                           [&](const auto& s, const auto& info) {
                                                             const TargetEstimateMsg m = dds::FromDds(s);
                                                             admit(m.sender, m, std::nullopt, i.estimate.reader, info);
                                                           });
  std::stable_sort(out.begin(), out.end(), [](const Envelope& a, const Envelope& b) { return a.sent < b.sent; });
  return out;
}

std::set<std::string> DdsBus::AlivePeers() const { return impl_->liveliness.Alive(); }

std::vector<std::string> DdsBus::TakeLostPeers() {
  std::vector<std::string> out;
  for (const auto& l : impl_->liveliness.TakeLosses()) out.push_back(l.node);
  return out;
}

const SampleGate& DdsBus::samples() const { return impl_->gate; }
const std::map<std::string, TrafficCount>& DdsBus::sent() const { return impl_->sent; }
const std::map<std::string, std::map<std::string, TrafficCount>>& DdsBus::received() const { return impl_->received; }

}  // namespace interceptor
