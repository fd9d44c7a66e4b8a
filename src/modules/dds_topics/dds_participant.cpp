// SPDX-License-Identifier: BSD-3-Clause
#include "dds_topics/dds_participant.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace apflight::dds {

bool valid_namespace(const char* ns) {
  const std::size_t n = std::strlen(ns);
  if (n < 1 || n > 31 || !std::isalpha(static_cast<unsigned char>(ns[0]))) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(ns[i]);
    if (!std::isalnum(c) && c != '_') return false;
  }
  return true;
}

void vehicle_namespace(int vehicle_id, char* buf, std::size_t size) {
  std::snprintf(buf, size, "vehicle%d", vehicle_id);
}

bool topic_name(const TopicEntry& e, const char* ns, char* buf, std::size_t size) {
  const int n = std::snprintf(buf, size, "rt/%s/fmu/%s/%s", ns,
                              e.direction == Direction::kOut ? "out" : "in", e.name);
  return n > 0 && static_cast<std::size_t>(n) < size;
}

const TopicEntry* find_entry(const char* name, Direction d) {
  for (int i = 0; i < kTopicEntryCount; ++i) {
    if (kTopics[i].direction == d && std::strcmp(kTopics[i].name, name) == 0) return &kTopics[i];
  }
  return nullptr;
}

dds_qos_t* create_qos(QosProfile p) {
  dds_qos_t* q = dds_create_qos();
  switch (p) {
    case QosProfile::kTelemetry:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosProfile::kEvent:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
      break;
    case QosProfile::kCommand:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 8);
      break;
    case QosProfile::kState:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, 0);
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
  }
  return q;
}

const char* to_string(QosProfile p) {
  switch (p) {
    case QosProfile::kTelemetry: return "best-effort, volatile, keep-last 1";
    case QosProfile::kEvent: return "reliable, volatile, keep-last 16";
    case QosProfile::kCommand: return "reliable, volatile, keep-last 8";
    case QosProfile::kState: return "reliable, transient-local, keep-last 1";
  }
  return "?";
}

dds_entity_t create_topic(dds_entity_t participant, const TopicEntry& e, const char* ns) {
  char name[kMaxNameLength];
  if (!topic_name(e, ns, name, sizeof(name))) return DDS_RETCODE_BAD_PARAMETER;
  return dds_create_topic(participant, e.descriptor, name, nullptr, nullptr);
}

void use_config_file(const char* path) {
  if (path == nullptr || path[0] == '\0') return;
  const std::string uri = std::string("file://") + path;
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
}

}  // namespace apflight::dds
