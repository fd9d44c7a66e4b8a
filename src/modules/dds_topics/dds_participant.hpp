// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The DDS naming, QoS and endpoint rules of the offboard link, shared by the vehicle's bridge
// and the ground side (apflight-gcs, tests): one place decides what a topic is called and
// which QoS it gets, from the generated table (msg/dds_topics.yaml).
#include <dds/dds.h>

#include <cstddef>

#include "apflight/dds/dds_topic_table.hpp"

namespace apflight::dds {

inline constexpr std::size_t kMaxNameLength = 96;

// A namespace is 1..31 characters of [A-Za-z0-9_], starting with a letter (ROS 2 rules).
bool valid_namespace(const char* ns);
// The vehicle namespace for a vehicle id: "vehicle<id>".
void vehicle_namespace(int vehicle_id, char* buf, std::size_t size);
// rt/<ns>/fmu/out/<topic> or rt/<ns>/fmu/in/<topic>; false if it does not fit.
bool topic_name(const TopicEntry& e, const char* ns, char* buf, std::size_t size);
// The entry for a bus topic in one direction, or nullptr.
const TopicEntry* find_entry(const char* name, Direction d);
// QoS of a profile, for readers and writers alike (dds_delete_qos it). Writers never block:
// a reliable write that cannot be queued fails at once instead of stalling the caller.
dds_qos_t* create_qos(QosProfile p);
const char* to_string(QosProfile p);
// Creates the DDS topic of an entry under a namespace (negative: a DDS error).
dds_entity_t create_topic(dds_entity_t participant, const TopicEntry& e, const char* ns);
// Selects a Cyclone configuration file (sets CYCLONEDDS_URI) before the first participant.
void use_config_file(const char* path);

}  // namespace apflight::dds
