// A participant of someone else's, for the tests that play an outsider on the fleet's domain:
// Cyclone's C API and the IDL's generated types, none of our node code.
#pragma once

#include <dds/dds.h>

#include "interceptor_msgs.h"

namespace interceptor::testing {

// A writer of `type` on `topic`, reliable; `latched`: transient local as well, as the task
// topics' readers ask (a volatile writer does not match them). `parent`: a participant, or a
// publisher of one (for a partition).
inline dds_entity_t ForeignWriter(dds_entity_t parent, const dds_topic_descriptor_t* type, const char* topic,
                                  bool latched = false) {
  const dds_entity_t t = dds_create_topic(dds_get_participant(parent), type, topic, nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  if (latched) dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t w = dds_create_writer(parent, t, q, nullptr);
  dds_delete_qos(q);
  return w;
}

}  // namespace interceptor::testing
