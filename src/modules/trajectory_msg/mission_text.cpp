// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory_msg/mission_text.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

namespace apflight::trajectory_msg {

bool read_mission_text(const std::string& path, std::string* text, std::string* error) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  if (!f || ss.str().empty()) {
    *error = "cannot read " + path;
    return false;
  }
  if (ss.str().size() > kMaxMissionText) {
    *error = path + " is longer than a mission_request holds (" + std::to_string(kMaxMissionText) +
             " bytes)";
    return false;
  }
  *text = ss.str();
  return true;
}

bool set_mission_text(const std::string& yaml, msg::MissionRequest* m) {
  if (yaml.size() > kMaxMissionText) return false;
  std::memset(m->scenario_yaml, 0, sizeof(m->scenario_yaml));
  std::memcpy(m->scenario_yaml, yaml.data(), yaml.size());
  m->text_length = static_cast<uint16_t>(yaml.size());
  return true;
}

}  // namespace apflight::trajectory_msg
