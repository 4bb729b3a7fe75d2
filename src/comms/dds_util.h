// Cyclone DDS plumbing shared by the DDS bus and the simulator link: entity ownership, QoS
// built from what each topic needs, taking samples off a reader, and the liveliness of the peers
// that write to a reader (each writer names its node in its user data). Internal to comms_dds.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <dds/dds.h>

namespace interceptor::dds {

// Throws std::runtime_error naming what failed when rc is a DDS error.
dds_return_t Check(dds_return_t rc, const char* what);

// Owns one DDS entity (participant, topic, reader, writer, waitset); deleting a participant
// deletes its children.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t h) : h_(h) {}
  Entity(Entity&& o) noexcept : h_(o.h_) { o.h_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) Reset(), h_ = o.h_, o.h_ = 0;
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { Reset(); }
  dds_entity_t get() const { return h_; }

 private:
  void Reset() {
    if (h_ > 0) dds_delete(h_);
    h_ = 0;
  }
  dds_entity_t h_ = 0;
};

struct QosSpec {
  bool reliable = false;
  bool transient_local = false;
  int depth = 1;       // keep last depth; 0: keep all
  double lease_s = 0;  // automatic liveliness with this lease (0: infinite)
  std::string node;    // put in the user data: who writes
  // Keep all's bound on the samples held (0: none). A reliable writer meeting a full reader waits
  // (its own queue fills), so that a flood fills the flooder's queue, not this process's memory.
  int max_samples = 0;
};
using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;
QosPtr MakeQos(const QosSpec& q);

// Calls f(sample, info) for every valid sample on the reader, taking them off it.
template <typename T, typename F>
int TakeEach(dds_entity_t reader, F&& f) {
  constexpr int kBatch = 64;
  int total = 0;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) f(*static_cast<const T*>(samples[i]), infos[i]), ++total;
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
  return total;
}

// Which named writers on a reader are alive (their liveliness lease holds), and when each was
// lost; and one owner per name. A name (a writer's user data, or the sender a sample claims)
// is owned by the participant whose writer first came alive under it, or that first sent a sample
// claiming it, until that participant's writer under the name is lost. Another participant's
// writer under an owned name is a claimant: its liveliness counts for nothing (alive or lost),
// and its samples claiming the name are not the owner's (Owns). Attach it to the reader's
// listener at creation.
class PeerLiveliness {
 public:
  void Attach(dds_listener_t* listener);
  std::set<std::string> Alive() const;  // the names whose owner's writer is alive
  struct Loss {
    std::string node;
    std::chrono::steady_clock::time_point at;
  };
  std::vector<Loss> TakeLosses();  // owners' writers lost; a claimant's loss is none
  // Whether the participant of `publication` (a writer matched on `reader`) owns `name`; a name
  // with no owner now is claimed by it. False for a writer no longer known, and for one written in
  // a partition other than `name` (with DDS Security, a node's permissions allow it its own only).
  bool Owns(dds_entity_t reader, dds_instance_handle_t publication, const std::string& name);

 private:
  using Guid = std::array<unsigned char, 16>;
  struct Writer {
    std::string name;
    std::string partition;  // its publisher's first partition ("" the default)
    std::optional<Guid> participant;
    bool alive = false;
  };
  static void OnChanged(dds_entity_t reader, const dds_liveliness_changed_status_t status, void* arg);
  // The writer's entry, its name and participant looked up once (under mu_).
  Writer& Known(dds_entity_t reader, dds_instance_handle_t h);
  mutable std::mutex mu_;
  std::map<dds_instance_handle_t, Writer> writers_;
  std::map<std::string, Guid> owners_;
  std::vector<Loss> losses_;
};

// Blocks until a reader has data or a timeout passes (a waitset on a read condition).
class DataWait {
 public:
  DataWait(dds_entity_t participant, dds_entity_t reader);
  void Wait(double timeout_s);

 private:
  Entity ws_, cond_;
};

// A publisher or subscriber of the participant in these partitions.
dds_entity_t CreatePublisher(dds_entity_t participant, const std::vector<std::string>& partitions);
dds_entity_t CreateSubscriber(dds_entity_t participant, const std::vector<std::string>& partitions);

// The node name a participant or endpoint carries in its user data ("" when none).
std::string UserDataName(const dds_qos_t* qos);

}  // namespace interceptor::dds
