#include "comms/sim_link.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>

#include "comms/dds_convert.h"
#include "comms/dds_util.h"

namespace interceptor {

namespace {

using ClockT = interceptor_msgs_msg_dds__SimClock_;
using FeedT = interceptor_msgs_msg_dds__VehicleFeed_;
using ImageT = interceptor_msgs_msg_dds__Image_;
using SetpointT = interceptor_msgs_msg_dds__Setpoint_;
using OrderT = interceptor_msgs_msg_dds__OperatorOrder_;

constexpr double kLease = 0.5;  // [s] an agent's setpoint writer: the simulator stops waiting for a dead one
constexpr int kFeedDepth = 4;
constexpr int kImageDepth = 8;
const char* kClockTopic = "rt/interceptor/sim/clock";
const char* kSetpointTopic = "rt/interceptor/sim/setpoint";
const char* kOrderTopic = "rt/interceptor/operator/order";
std::string FeedTopic(const std::string& uav) { return "rt/" + uav + "/sim/feed"; }
std::string ImageTopic(const std::string& uav) { return "rt/" + uav + "/sim/image"; }

dds_entity_t Topic(dds_entity_t pp, const dds_topic_descriptor_t* desc, const std::string& name) {
  return dds::Check(dds_create_topic(pp, desc, name.c_str(), nullptr, nullptr), name.c_str());
}
dds_entity_t Writer(dds_entity_t pp, dds_entity_t topic, dds::QosSpec q, const std::string& node) {
  q.node = node;
  return dds::Check(dds_create_writer(pp, topic, dds::MakeQos(q).get(), nullptr), "create writer");
}
dds_entity_t Reader(dds_entity_t pp, dds_entity_t topic, const dds::QosSpec& q, dds_listener_t* l = nullptr) {
  return dds::Check(dds_create_reader(pp, topic, dds::MakeQos(q).get(), l), "create reader");
}

const dds::QosSpec kClockQos{true, false, 1, 0, ""};
const dds::QosSpec kFeedQos{true, false, kFeedDepth, 0, ""};
const dds::QosSpec kImageQos{true, false, kImageDepth, 0, ""};
const dds::QosSpec kSetpointWriterQos{true, false, 0, kLease, ""};
const dds::QosSpec kSetpointReaderQos{true, false, 0, 0, ""};
const dds::QosSpec kOrderQos{true, false, 8, 0, ""};

SimClockMsg FromDds(const ClockT& c) { return {c.step, c.t, c.done}; }

}  // namespace

// --- the simulator's end ---

struct SimServerLink::Impl {
  std::shared_ptr<DdsDomain> domain;
  dds::PeerLiveliness liveliness;   // before the reader: its listener calls it until it is gone
  dds::Entity setpoint_subscriber;  // partitioned: in the vehicles' partitions
  dds::Entity clock_topic, clock_writer, setpoint_topic, setpoint_reader;
  std::map<std::string, dds::Entity> feed_topics, feed_writers, image_topics, image_writers;
  std::unique_ptr<dds::DataWait> wait;
  SampleGate gate;  // the fleet's vehicles are the known senders
};

SimServerLink::SimServerLink(std::shared_ptr<DdsDomain> domain, const std::vector<std::string>& uavs)
    : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  i.domain = std::move(domain);
  i.gate = SampleGate(std::set<std::string>(uavs.begin(), uavs.end()));
  const dds_entity_t pp = i.domain->participant();
  const std::string& node = i.domain->node();
  i.clock_topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__SimClock__desc, kClockTopic));
  i.clock_writer = dds::Entity(Writer(pp, i.clock_topic.get(), kClockQos, node));
  for (const std::string& u : uavs) {
    i.feed_topics[u] = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__VehicleFeed__desc, FeedTopic(u)));
    i.feed_writers[u] = dds::Entity(Writer(pp, i.feed_topics[u].get(), kFeedQos, node));
    i.image_topics[u] = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__Image__desc, ImageTopic(u)));
    i.image_writers[u] = dds::Entity(Writer(pp, i.image_topics[u].get(), kImageQos, node));
  }
  i.setpoint_topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__Setpoint__desc, kSetpointTopic));
  dds_listener_t* l = dds_create_listener(nullptr);
  i.liveliness.Attach(l);
  // Partitioned (DDS Security): each agent writes its set-points in its vehicle's partition.
  if (i.domain->partitioned()) i.setpoint_subscriber = dds::Entity(dds::CreateSubscriber(pp, uavs));
  i.setpoint_reader = dds::Entity(Reader(i.domain->partitioned() ? i.setpoint_subscriber.get() : pp,
                                         i.setpoint_topic.get(), kSetpointReaderQos, l));
  dds_delete_listener(l);
  i.wait = std::make_unique<dds::DataWait>(pp, i.setpoint_reader.get());
}

SimServerLink::~SimServerLink() = default;

void SimServerLink::PublishClock(const SimClockMsg& c) {
  const ClockT s{c.step, c.t, c.done};
  dds::Check(dds_write(impl_->clock_writer.get(), &s), "write clock");
}

void SimServerLink::PublishFeed(const VehicleFeedMsg& f) {
  auto it = impl_->feed_writers.find(f.uav);
  if (it == impl_->feed_writers.end()) throw std::invalid_argument("sim link: no UAV " + f.uav);
  dds::Holder h;
  FeedT s{};
  s.uav = dds::Str(f.uav);
  s.step = f.step;
  s.t = f.t;
  s.p_w = dds::ToDds(f.state.p_W);
  s.v_w = dds::ToDds(f.state.v_W);
  dds::ToDds(f.state.R_WB, s.r_wb);
  s.w_b = dds::ToDds(f.state.w_B);
  s.yaw = f.state.yaw;
  s.armed = f.state.armed;
  s.airborne = f.state.airborne;
  s.arm_extended = f.state.arm_extended;
  s.limit_switch = f.state.limit_switch;
  s.dead = f.state.dead;
  s.images = f.images;
  s.vehicle_bytes = f.vehicle_bytes;
  s.link_ok = f.state.link_ok;
  for (const Detections& d : f.percepts) h.percepts.push_back(dds::ToDds(d, h));
  s.percepts._maximum = s.percepts._length = static_cast<uint32_t>(h.percepts.size());
  s.percepts._buffer = h.percepts.data();
  s.percepts._release = false;
  dds::Check(dds_write(it->second.get(), &s), "write feed");
}

void SimServerLink::PublishImage(const ImageMsg& im) {
  auto it = impl_->image_writers.find(im.uav);
  if (it == impl_->image_writers.end()) throw std::invalid_argument("sim link: no UAV " + im.uav);
  ImageT s{};
  s.uav = dds::Str(im.uav);
  s.camera = dds::Str(im.camera);
  s.step = im.step;
  s.t_capture = im.t_capture;
  dds::CameraToDds(im.K, im.X_WC, s);
  s.bgr._maximum = s.bgr._length = static_cast<uint32_t>(im.bgr.size());
  s.bgr._buffer = const_cast<uint8_t*>(im.bgr.data());
  s.bgr._release = false;
  dds::Check(dds_write(it->second.get(), &s), "write image");
}

std::vector<SetpointMsg> SimServerLink::TakeSetpoints(double timeout_s) {
  std::vector<SetpointMsg> out;
  const auto take = [&] {
    dds::TakeEach<SetpointT>(impl_->setpoint_reader.get(), [&](const SetpointT& s, const dds_sample_info_t& info) {
      dds::Checked<SetpointMsg> c = dds::FromDds(s);
      // One owner per vehicle: the agent whose set-point writer came first (a second agent of a
      // live vehicle, or a hijacker's writer, is refused and counted).
      if (!c.fault && !impl_->liveliness.Owns(impl_->setpoint_reader.get(), info.publication_handle, c.value.uav))
        c.fault = SampleFault::kNotOwner;
      if (impl_->gate.Admit(c.value.uav, c.fault)) out.push_back(std::move(c.value));
    });
  };
  take();
  if (out.empty() && timeout_s > 0) {
    impl_->wait->Wait(timeout_s);
    take();
  }
  return out;
}

const SampleGate& SimServerLink::samples() const { return impl_->gate; }

std::set<std::string> SimServerLink::AliveAgents() const { return impl_->liveliness.Alive(); }

std::vector<std::string> SimServerLink::TakeLostAgents() {
  std::vector<std::string> out;
  for (const auto& l : impl_->liveliness.TakeLosses()) out.push_back(l.node);
  return out;
}

// --- an agent's end ---

struct AgentLink::Impl {
  std::shared_ptr<DdsDomain> domain;
  std::string uav;
  dds::Entity setpoint_publisher;  // partitioned: in its vehicle's partition
  dds::Entity clock_topic, clock_reader, feed_topic, feed_reader, image_topic, image_reader, setpoint_topic,
      setpoint_writer;
  std::unique_ptr<dds::DataWait> feed_wait, image_wait;
  std::vector<VehicleFeedMsg> feeds;  // received, not yet returned
  std::vector<ImageMsg> images;
  SampleGate gate;  // what the feed and image readers refused; the agent's own vehicle is the known sender
};

AgentLink::AgentLink(std::shared_ptr<DdsDomain> domain, const std::string& uav) : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  i.domain = std::move(domain);
  i.uav = uav;
  i.gate = SampleGate({uav});
  const dds_entity_t pp = i.domain->participant();
  i.clock_topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__SimClock__desc, kClockTopic));
  i.clock_reader = dds::Entity(Reader(pp, i.clock_topic.get(), kClockQos));
  i.feed_topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__VehicleFeed__desc, FeedTopic(uav)));
  i.feed_reader = dds::Entity(Reader(pp, i.feed_topic.get(), kFeedQos));
  i.image_topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__Image__desc, ImageTopic(uav)));
  i.image_reader = dds::Entity(Reader(pp, i.image_topic.get(), kImageQos));
  i.setpoint_topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__Setpoint__desc, kSetpointTopic));
  if (i.domain->partitioned()) i.setpoint_publisher = dds::Entity(dds::CreatePublisher(pp, {uav}));
  i.setpoint_writer = dds::Entity(Writer(i.domain->partitioned() ? i.setpoint_publisher.get() : pp,
                                         i.setpoint_topic.get(), kSetpointWriterQos, uav));
  i.feed_wait = std::make_unique<dds::DataWait>(pp, i.feed_reader.get());
  i.image_wait = std::make_unique<dds::DataWait>(pp, i.image_reader.get());
}

AgentLink::~AgentLink() = default;

std::optional<VehicleFeedMsg> AgentLink::WaitFeed(double timeout_s) {
  Impl& i = *impl_;
  const auto take = [&] {
    dds::TakeEach<FeedT>(i.feed_reader.get(), [&](const FeedT& s, const dds_sample_info_t&) {
      VehicleFeedMsg f;
      std::optional<SampleFault> fault;
      f.uav = dds::FromDds(s.uav);
      f.step = s.step;
      f.t = s.t;
      f.state.stamp = s.t;
      f.state.p_W = dds::FromDds(s.p_w);
      f.state.v_W = dds::FromDds(s.v_w);
      f.state.R_WB = dds::MatFromDds(s.r_wb);
      f.state.w_B = dds::FromDds(s.w_b);
      f.state.yaw = s.yaw;
      f.state.armed = s.armed;
      f.state.airborne = s.airborne;
      f.state.arm_extended = s.arm_extended;
      f.state.limit_switch = s.limit_switch;
      f.state.dead = s.dead;
      f.images = s.images;
      f.vehicle_bytes = s.vehicle_bytes;
      f.state.link_ok = s.link_ok;
      for (uint32_t k = 0; k < s.percepts._length && !fault; ++k) {
        dds::Checked<Detections> d = dds::FromDds(s.percepts._buffer[k], f.uav);
        fault = d.fault;
        f.percepts.push_back(std::move(d.value));
      }
      if (!fault) fault = CheckState(f.state);
      if (!fault && f.images < 0) fault = SampleFault::kOutOfBounds;
      if (i.gate.Admit(f.uav, fault)) i.feeds.push_back(std::move(f));
    });
  };
  take();
  if (i.feeds.empty() && timeout_s > 0) {
    i.feed_wait->Wait(timeout_s);
    take();
  }
  if (i.feeds.empty()) return std::nullopt;
  VehicleFeedMsg f = std::move(i.feeds.front());
  i.feeds.erase(i.feeds.begin());
  return f;
}

std::vector<ImageMsg> AgentLink::TakeImages(std::uint64_t step, int count, double timeout_s) {
  Impl& i = *impl_;
  const auto take = [&] {
    dds::TakeEach<ImageT>(i.image_reader.get(), [&](const ImageT& s, const dds_sample_info_t&) {
      ImageMsg m;
      m.uav = dds::FromDds(s.uav);
      m.camera = dds::FromDds(s.camera);
      m.step = s.step;
      m.t_capture = s.t_capture;
      dds::CameraFromDds(s, m.K, m.X_WC);
      // The size is checked before the data is copied or read as a picture. A frame without its
      // pixels is announced: they come on its camera's stream (ServeOptions::cameras).
      const bool announced = s.bgr._length == 0 && s.width > 0 && s.height > 0;
      std::optional<SampleFault> fault = CheckImageSize(
          s.width, s.height,
          announced ? static_cast<std::uint64_t>(s.width) * static_cast<std::uint64_t>(s.height) * 3 : s.bgr._length);
      if (!fault) fault = CheckCamera(m.K, m.X_WC);
      if (!i.gate.Admit(m.uav, fault)) return;
      m.bgr.assign(s.bgr._buffer, s.bgr._buffer + s.bgr._length);
      i.images.push_back(std::move(m));
    });
  };
  const auto have = [&] {
    return std::count_if(i.images.begin(), i.images.end(), [&](const ImageMsg& m) { return m.step == step; });
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  take();
  while (have() < count && std::chrono::steady_clock::now() < deadline) {
    i.image_wait->Wait(std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count());
    take();
  }
  std::vector<ImageMsg> out, later;
  for (ImageMsg& m : i.images) {
    if (m.step == step)
      out.push_back(std::move(m));
    else if (m.step > step)
      later.push_back(std::move(m));  // older ones are stale: dropped
  }
  i.images = std::move(later);
  return out;
}

const SampleGate& AgentLink::samples() const { return impl_->gate; }

void AgentLink::PublishSetpoint(const SetpointMsg& m) {
  SetpointT s{};
  s.uav = dds::Str(m.uav);
  s.step = m.step;
  s.stamp = m.cmd.stamp;
  s.mode = static_cast<uint8_t>(m.cmd.mode);
  s.v_w = dds::ToDds(m.cmd.v_W);
  s.yaw_rate = m.cmd.yaw_rate;
  s.takeoff_altitude = m.cmd.takeoff_altitude;
  s.extend_arm = m.cmd.extend_arm;
  s.task = static_cast<uint8_t>(m.task);
  s.vehicle_bytes = m.vehicle_bytes;
  dds::Check(dds_write(impl_->setpoint_writer.get(), &s), "write setpoint");
}

std::optional<SimClockMsg> AgentLink::LatestClock() {
  std::optional<SimClockMsg> out;
  dds::TakeEach<ClockT>(impl_->clock_reader.get(),
                        [&](const ClockT& c, const dds_sample_info_t&) { out = FromDds(c); });
  return out;
}

// --- the clock alone ---

struct ClockLink::Impl {
  std::shared_ptr<DdsDomain> domain;
  dds::Entity topic, reader;
  std::unique_ptr<dds::DataWait> wait;
};

ClockLink::ClockLink(std::shared_ptr<DdsDomain> domain) : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  i.domain = std::move(domain);
  const dds_entity_t pp = i.domain->participant();
  i.topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__SimClock__desc, kClockTopic));
  i.reader = dds::Entity(Reader(pp, i.topic.get(), kClockQos));
  i.wait = std::make_unique<dds::DataWait>(pp, i.reader.get());
}

ClockLink::~ClockLink() = default;

std::optional<SimClockMsg> ClockLink::WaitClock(double timeout_s) {
  std::optional<SimClockMsg> out;
  const auto take = [&] {
    dds::TakeEach<ClockT>(impl_->reader.get(), [&](const ClockT& c, const dds_sample_info_t&) { out = FromDds(c); });
  };
  take();
  if (!out && timeout_s > 0) {
    impl_->wait->Wait(timeout_s);
    take();
  }
  return out;
}

// --- an operator's orders ---

struct OperatorLink::Impl {
  std::shared_ptr<DdsDomain> domain;
  std::string sender;
  dds::Entity topic, writer, reader;
};

OperatorLink::OperatorLink(std::shared_ptr<DdsDomain> domain, End end, const std::string& sender)
    : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  i.domain = std::move(domain);
  i.sender = sender;
  const dds_entity_t pp = i.domain->participant();
  i.topic = dds::Entity(Topic(pp, &interceptor_msgs_msg_dds__OperatorOrder__desc, kOrderTopic));
  if (end == End::kOperator)
    i.writer = dds::Entity(Writer(pp, i.topic.get(), kOrderQos, sender));
  else
    i.reader = dds::Entity(Reader(pp, i.topic.get(), kOrderQos));
}

OperatorLink::~OperatorLink() = default;

bool OperatorLink::Send(OperatorOrder order, double wait_s) {
  Impl& i = *impl_;
  if (!i.writer.get()) throw std::logic_error("OperatorLink: the master's end sends nothing");
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  dds_publication_matched_status_t matched{};
  while (dds_get_publication_matched_status(i.writer.get(), &matched) == DDS_RETCODE_OK && matched.current_count == 0) {
    if (std::chrono::steady_clock::now() >= end) return false;
    dds_sleepfor(DDS_MSECS(20));
  }
  OrderT o{};
  o.sender = dds::Str(i.sender);
  o.order = static_cast<std::uint8_t>(order);
  o.stamp = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  dds::Check(dds_write(i.writer.get(), &o), "write operator order");
  const double left = std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
  return dds_wait_for_acks(i.writer.get(), static_cast<dds_duration_t>(std::max(left, 0.5) * 1e9)) == DDS_RETCODE_OK;
}

std::vector<std::pair<OperatorOrder, std::string>> OperatorLink::Take() {
  Impl& i = *impl_;
  std::vector<std::pair<OperatorOrder, std::string>> out;
  if (!i.reader.get()) return out;
  dds::TakeEach<OrderT>(i.reader.get(), [&](const OrderT& o, const dds_sample_info_t&) {
    if (o.order == static_cast<std::uint8_t>(OperatorOrder::kLandAll))
      out.emplace_back(OperatorOrder::kLandAll, dds::FromDds(o.sender));
  });
  return out;
}

}  // namespace interceptor
