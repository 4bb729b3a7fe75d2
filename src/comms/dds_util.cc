#include "comms/dds_util.h"

#include "comms/dds_domain.h"

#include <algorithm>
#include <stdexcept>

namespace interceptor::dds {

dds_return_t Check(dds_return_t rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string("dds: ") + what + ": " + dds_strretcode(rc));
  return rc;
}

QosPtr MakeQos(const QosSpec& q) {
  QosPtr qos(dds_create_qos(), &dds_delete_qos);
  dds_qset_reliability(qos.get(), q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(200));
  dds_qset_durability(qos.get(), q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  // Cyclone keeps a transient-local writer's history for late joiners by the durability
  // service's depth, not the history's.
  if (q.transient_local && q.depth > 0)
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  if (q.depth > 0)
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  else
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  if (q.max_samples > 0) dds_qset_resource_limits(qos.get(), q.max_samples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  if (q.lease_s > 0)
    dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, static_cast<dds_duration_t>(q.lease_s * 1e9));
  if (!q.node.empty()) dds_qset_userdata(qos.get(), q.node.data(), q.node.size());
  return qos;
}

namespace {
QosPtr PartitionQos(const std::vector<std::string>& partitions) {
  QosPtr qos(dds_create_qos(), &dds_delete_qos);
  std::vector<const char*> names;
  for (const std::string& p : partitions) names.push_back(p.c_str());
  dds_qset_partition(qos.get(), static_cast<std::uint32_t>(names.size()), names.data());
  return qos;
}
}  // namespace

dds_entity_t CreatePublisher(dds_entity_t participant, const std::vector<std::string>& partitions) {
  return Check(dds_create_publisher(participant, PartitionQos(partitions).get(), nullptr), "create publisher");
}

dds_entity_t CreateSubscriber(dds_entity_t participant, const std::vector<std::string>& partitions) {
  return Check(dds_create_subscriber(participant, PartitionQos(partitions).get(), nullptr), "create subscriber");
}

std::string UserDataName(const dds_qos_t* qos) {
  void* value = nullptr;
  size_t sz = 0;
  if (!qos || !dds_qget_userdata(qos, &value, &sz) || !value) return "";
  std::string name(static_cast<const char*>(value), sz);
  dds_free(value);
  return name;
}

}  // namespace interceptor::dds

namespace interceptor {

DdsDomain::DdsDomain(int domain, const std::string& node, bool partitioned) : partitioned_(partitioned), node_(node) {
  dds::QosPtr qos(dds_create_qos(), &dds_delete_qos);
  dds_qset_userdata(qos.get(), node.data(), node.size());
  dds_qset_entity_name(qos.get(), node.c_str());
  participant_ = dds::Check(
      dds_create_participant(domain < 0 ? DDS_DOMAIN_DEFAULT : static_cast<dds_domainid_t>(domain), qos.get(), nullptr),
      "create participant (check CYCLONEDDS_URI)");
}

DdsDomain::~DdsDomain() {
  if (participant_ > 0) dds_delete(participant_);
}

}  // namespace interceptor

namespace interceptor::dds {

DataWait::DataWait(dds_entity_t participant, dds_entity_t reader)
    : ws_(Check(dds_create_waitset(participant), "create waitset")),
      cond_(Check(dds_create_readcondition(reader, DDS_ANY_STATE), "create read condition")) {
  Check(dds_waitset_attach(ws_.get(), cond_.get(), 0), "attach");
}

void DataWait::Wait(double timeout_s) {
  dds_attach_t x;
  dds_waitset_wait(ws_.get(), &x, 1, static_cast<dds_duration_t>(timeout_s * 1e9));
}

void PeerLiveliness::Attach(dds_listener_t* listener) {
  dds_lset_liveliness_changed_arg(listener, &OnChanged, this, true);
}

PeerLiveliness::Writer& PeerLiveliness::Known(dds_entity_t reader, dds_instance_handle_t h) {
  Writer& w = writers_[h];
  if (w.participant) return w;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, h)) {
    if (w.name.empty()) w.name = UserDataName(ep->qos);
    std::uint32_t n = 0;
    char** parts = nullptr;
    if (dds_qget_partition(ep->qos, &n, &parts) && parts) {
      if (n > 0 && parts[0]) w.partition = parts[0];
      for (std::uint32_t i = 0; i < n; ++i) dds_free(parts[i]);
      dds_free(parts);
    }
    Guid g{};
    std::copy(std::begin(ep->participant_key.v), std::end(ep->participant_key.v), g.begin());
    w.participant = g;
    dds_builtintopic_free_endpoint(ep);
  }
  return w;
}

void PeerLiveliness::OnChanged(dds_entity_t reader, const dds_liveliness_changed_status_t status, void* arg) {
  auto* self = static_cast<PeerLiveliness*>(arg);
  std::lock_guard<std::mutex> lock(self->mu_);
  Writer& w = self->Known(reader, status.last_publication_handle);
  if (w.name.empty() || !w.participant) return;
  const auto owner = self->owners_.find(w.name);
  if (status.alive_count_change > 0) {
    w.alive = true;
    if (owner == self->owners_.end()) self->owners_[w.name] = *w.participant;
  } else if (status.alive_count_change < 0) {
    const bool was = w.alive;
    w.alive = false;
    if (owner == self->owners_.end() || owner->second != *w.participant) return;  // a claimant's
    self->owners_.erase(owner);
    if (was) self->losses_.push_back({w.name, std::chrono::steady_clock::now()});
  }
}

bool PeerLiveliness::Owns(dds_entity_t reader, dds_instance_handle_t publication, const std::string& name) {
  std::lock_guard<std::mutex> lock(mu_);
  const Writer& w = Known(reader, publication);
  if (!w.participant || (!w.partition.empty() && w.partition != name)) return false;
  const auto [it, claimed] = owners_.try_emplace(name, *w.participant);
  return claimed || it->second == *w.participant;
}

std::set<std::string> PeerLiveliness::Alive() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::set<std::string> out;
  for (const auto& [h, w] : writers_)
    if (w.alive && w.participant)
      if (auto it = owners_.find(w.name); it != owners_.end() && it->second == *w.participant) out.insert(w.name);
  return out;
}

std::vector<PeerLiveliness::Loss> PeerLiveliness::TakeLosses() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<Loss> out;
  out.swap(losses_);
  return out;
}

}  // namespace interceptor::dds
