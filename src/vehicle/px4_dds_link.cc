#include "vehicle/px4_dds_link.h"

#include <memory>
#include <stdexcept>

#include "vehicle/px4_dds.h"

namespace interceptor::vehicle {

namespace mav = interceptor::mavlink;
using px4::Topic;

namespace {

const dds_topic_descriptor_t* DescriptorOf(Topic t) {
  switch (t) {
    case Topic::kOffboardControlMode: return &px4_msgs_msg_dds__OffboardControlMode__desc;
    case Topic::kTrajectorySetpoint: return &px4_msgs_msg_dds__TrajectorySetpoint__desc;
    case Topic::kVehicleCommand: return &px4_msgs_msg_dds__VehicleCommand__desc;
    case Topic::kVehicleCommandAck: return &px4_msgs_msg_dds__VehicleCommandAck__desc;
    case Topic::kVehicleOdometry: return &px4_msgs_msg_dds__VehicleOdometry__desc;
    case Topic::kVehicleStatus: return &px4_msgs_msg_dds__VehicleStatus__desc;
    case Topic::kVehicleLandDetected: return &px4_msgs_msg_dds__VehicleLandDetected__desc;
  }
  return nullptr;
}

dds_entity_t Checked(dds_entity_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("px4:dds: cannot create the " + what + ": " + dds_strretcode(e));
  return e;
}

using QosHandle = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;
QosHandle QosOf(const px4::Qos& q) {
  QosHandle qos(dds_create_qos(), &dds_delete_qos);
  dds_qset_reliability(qos.get(), q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_durability(qos.get(), q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  return qos;
}

// Every valid sample on `reader`, taken, given to f in arrival order.
template <class T, class F>
void TakeAll(dds_entity_t reader, F&& f) {
  constexpr int kBatch = 16;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) f(*static_cast<const T*>(samples[i]));
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

std::size_t Index(Topic t) { return static_cast<std::size_t>(t); }

}  // namespace

Px4DdsLink::Px4DdsLink(dds_entity_t participant, const std::string& ns, Px4DdsSide side, std::uint8_t sysid)
    : ns_(ns),
      side_(side),
      sysid_(sysid),
      encoder_(sysid, side == Px4DdsSide::kCompanion ? mav::kMavCompIdAutopilot1 : mav::kMavCompIdOnboardComputer),
      topics_(px4::kTopics.size(), 0),
      writers_(px4::kTopics.size(), 0),
      readers_(px4::kTopics.size(), 0) {
  waitset_ = Checked(dds_create_waitset(participant), "waitset");
  for (Topic t : px4::kTopics) {
    const std::string name = px4::DdsTopicName(t, ns);
    const std::size_t i = Index(t);
    topics_[i] = Checked(dds_create_topic(participant, DescriptorOf(t), name.c_str(), nullptr, nullptr), name);
    const bool we_write = px4::ToAutopilot(t) == (side == Px4DdsSide::kCompanion);
    const QosHandle qos = QosOf(side == Px4DdsSide::kCompanion ? px4::CompanionQos(t) : px4::AutopilotQos(t));
    if (we_write) {
      writers_[i] = Checked(dds_create_writer(participant, topics_[i], qos.get(), nullptr), "writer of " + name);
    } else {
      readers_[i] = Checked(dds_create_reader(participant, topics_[i], qos.get(), nullptr), "reader of " + name);
      dds_set_status_mask(readers_[i], DDS_DATA_AVAILABLE_STATUS);
      dds_waitset_attach(waitset_, readers_[i], readers_[i]);
    }
  }
}

Px4DdsLink::~Px4DdsLink() {
  for (const auto* entities : {&readers_, &writers_, &topics_})
    for (dds_entity_t e : *entities)
      if (e > 0) dds_delete(e);
  if (waitset_ > 0) dds_delete(waitset_);
}

std::string Px4DdsLink::Describe() const {
  return "px4:dds" + (ns_.empty() ? std::string() : ":" + ns_) +
         (side_ == Px4DdsSide::kCompanion ? " (companion)" : " (autopilot)");
}

template <class M>
void Px4DdsLink::Frame(const M& msg, std::vector<std::uint8_t>* out) {
  const std::vector<std::uint8_t> f = encoder_.Encode(msg, 0);
  if (!out) {
    bytes_sent_ += f.size();
    return;
  }
  out->insert(out->end(), f.begin(), f.end());
  bytes_received_ += f.size();
}

void Px4DdsLink::Write(Topic topic, const void* sample) {
  const dds_return_t rc = dds_write(writers_[Index(topic)], sample);
  if (rc < 0) throw std::runtime_error("px4:dds: write failed: " + std::string(dds_strretcode(rc)));
}

void Px4DdsLink::Send(std::span<const std::uint8_t> bytes) {
  std::vector<mav::Frame> frames;
  parser_.Feed(bytes, frames);
  bool moved = false;  // a position or an attitude among the frames: one odometry for them all
  for (const mav::Frame& f : frames) {
    if (side_ == Px4DdsSide::kCompanion)
      SendFromCompanion(f);
    else
      moved |= SendFromAutopilot(f);
  }
  if (moved && position_) {
    const px4::VehicleOdometry o = px4::ToOdometry(*position_, attitude_.value_or(mav::AttitudeQuaternion{}), now_us_);
    Write(Topic::kVehicleOdometry, &o);
    const auto [p, q] = px4::FromOdometry(o);
    Frame(p, nullptr);
    Frame(q, nullptr);
  }
}

void Px4DdsLink::SendFromCompanion(const mav::Frame& f) {
  if (auto sp = mav::Decode<mav::SetPositionTargetLocalNed>(f)) {
    now_us_ = std::uint64_t{sp->time_boot_ms} * 1000;
    const px4::OffboardControlMode mode = px4::VelocityControlMode(now_us_);
    const px4::TrajectorySetpoint t = px4::ToTrajectorySetpoint(*sp, now_us_);
    Write(Topic::kOffboardControlMode, &mode);
    Write(Topic::kTrajectorySetpoint, &t);
    Frame(px4::FromTrajectorySetpoint(t, sp->target_system), nullptr);
  } else if (auto c = mav::Decode<mav::CommandLong>(f)) {
    const px4::VehicleCommand v = px4::ToVehicleCommand(*c, now_us_, f.sysid, f.compid);
    Write(Topic::kVehicleCommand, &v);
    Frame(px4::FromVehicleCommand(v), nullptr);
  }
}

bool Px4DdsLink::SendFromAutopilot(const mav::Frame& f) {
  if (auto hb = mav::Decode<mav::Heartbeat>(f)) {
    const px4::VehicleStatus s = px4::ToStatus(*hb, sysid_, now_us_);
    Write(Topic::kVehicleStatus, &s);
    Frame(px4::FromStatus(s), nullptr);
  } else if (auto aq = mav::Decode<mav::AttitudeQuaternion>(f)) {
    attitude_ = *aq;
    now_us_ = std::uint64_t{aq->time_boot_ms} * 1000;
    return true;
  } else if (auto lp = mav::Decode<mav::LocalPositionNed>(f)) {
    position_ = *lp;
    now_us_ = std::uint64_t{lp->time_boot_ms} * 1000;
    return true;
  } else if (auto es = mav::Decode<mav::ExtendedSysState>(f)) {
    const px4::VehicleLandDetected l = px4::ToLandDetected(*es, now_us_);
    Write(Topic::kVehicleLandDetected, &l);
    Frame(px4::FromLandDetected(l), nullptr);
  } else if (auto ack = mav::Decode<mav::CommandAck>(f)) {
    const px4::VehicleCommandAck a = px4::ToAck(*ack, now_us_);
    Write(Topic::kVehicleCommandAck, &a);
    Frame(px4::FromAck(a), nullptr);
  }
  return false;
}

std::size_t Px4DdsLink::TakeAsCompanion(std::vector<std::uint8_t>& out) {
  const std::size_t before = out.size();
  TakeAll<px4::VehicleStatus>(readers_[Index(Topic::kVehicleStatus)],
                              [&](const px4::VehicleStatus& s) { Frame(px4::FromStatus(s), &out); });
  TakeAll<px4::VehicleOdometry>(readers_[Index(Topic::kVehicleOdometry)], [&](const px4::VehicleOdometry& o) {
    const auto [p, q] = px4::FromOdometry(o);
    Frame(p, &out);
    Frame(q, &out);
  });
  TakeAll<px4::VehicleLandDetected>(readers_[Index(Topic::kVehicleLandDetected)],
                                    [&](const px4::VehicleLandDetected& l) { Frame(px4::FromLandDetected(l), &out); });
  TakeAll<px4::VehicleCommandAck>(readers_[Index(Topic::kVehicleCommandAck)],
                                  [&](const px4::VehicleCommandAck& a) { Frame(px4::FromAck(a), &out); });
  return out.size() - before;
}

std::size_t Px4DdsLink::TakeAsAutopilot(std::vector<std::uint8_t>& out) {
  const std::size_t before = out.size();
  TakeAll<px4::OffboardControlMode>(readers_[Index(Topic::kOffboardControlMode)],
                                    [](const px4::OffboardControlMode&) {});  // PX4's proof of a live companion
  TakeAll<px4::TrajectorySetpoint>(readers_[Index(Topic::kTrajectorySetpoint)], [&](const px4::TrajectorySetpoint& t) {
    Frame(px4::FromTrajectorySetpoint(t, sysid_), &out);
  });
  TakeAll<px4::VehicleCommand>(readers_[Index(Topic::kVehicleCommand)],
                               [&](const px4::VehicleCommand& v) { Frame(px4::FromVehicleCommand(v), &out); });
  return out.size() - before;
}

std::size_t Px4DdsLink::Receive(std::vector<std::uint8_t>& out, double timeout_s) {
  const auto take = [&] { return side_ == Px4DdsSide::kCompanion ? TakeAsCompanion(out) : TakeAsAutopilot(out); };
  std::size_t n = take();
  if (n == 0 && timeout_s > 0) {
    dds_waitset_wait(waitset_, nullptr, 0, static_cast<dds_duration_t>(timeout_s * 1e9));
    n = take();
  }
  return n;
}

}  // namespace interceptor::vehicle
