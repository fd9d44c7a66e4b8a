// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/mission_protocol.hpp"

#include <cstdio>

#include "mavlink/mav_enums.hpp"
#include "mavlink/mission_items.hpp"

namespace apflight::mavlink {

bool MissionProtocol::admit(const MissionPartner& from, uint8_t mission_type) {
  // A plan in progress belongs to its upload: nobody starts another until the verdict.
  if (state_ == State::kIdle || (state_ != State::kPlanning && from == partner_)) return true;
  ++stats_.denied;
  out_->send_ack(from, kMissionDenied, mission_type);
  return false;
}

void MissionProtocol::on_count(const MissionCount& m, const MissionPartner& from, uint64_t now_us) {
  if (!admit(from, m.mission_type)) return;
  if (m.mission_type != kMissionTypeMission) {
    out_->send_ack(from, kMissionUnsupported, m.mission_type);  // no fence, no rally points
    return;
  }
  partner_ = from;
  last_upload_done_ = false;
  if (m.count == 0) {  // an empty upload clears the mission
    stored_count_ = 0;
    state_ = State::kIdle;
    out_->send_ack(from, kMissionAccepted, m.mission_type);
    return;
  }
  if (m.count > kMaxItems) {
    state_ = State::kIdle;
    char text[80];
    std::snprintf(text, sizeof text, "mission: %u items, at most %d", m.count, kMaxItems);
    end_upload(kMissionNoSpace, text);
    return;
  }
  state_ = State::kReceiving;
  incoming_count_ = m.count;
  next_seq_ = 0;
  retries_ = 0;
  request_next(now_us);
}

void MissionProtocol::request_next(uint64_t now_us) {
  out_->send_request(partner_, static_cast<uint16_t>(next_seq_));
  deadline_us_ = now_us + kRetryTimeoutUs;
}

void MissionProtocol::on_item(const MissionItemInt& m, const MissionPartner& from,
                              uint64_t now_us) {
  if (state_ == State::kReceiving && from == partner_) {
    if (m.seq == next_seq_) {
      incoming_[static_cast<std::size_t>(next_seq_++)] = m;
      retries_ = 0;
      if (next_seq_ == incoming_count_) {
        finish_upload(now_us);
      } else {
        request_next(now_us);
      }
    } else if (m.seq > next_seq_) {
      ++stats_.malformed;  // skipped ahead: ask again for the one expected
      request_next(now_us);
    }
    // An item before the expected one is a retransmission that crossed our request.
    return;
  }
  if (state_ == State::kPlanning && from == partner_) return;  // the last item again
  if (state_ == State::kIdle && last_upload_done_ && from == last_upload_partner_ &&
      m.seq + 1 == incoming_count_) {
    out_->send_ack(from, last_upload_result_, kMissionTypeMission);  // our ACK was lost
    return;
  }
  ++stats_.malformed;
}

void MissionProtocol::finish_upload(uint64_t now_us) {
  const MissionConversion c = mission_to_scenario(
      incoming_.data(), static_cast<std::size_t>(incoming_count_), home_, start_ned_m_);
  if (!c.ok) return end_upload(c.result, c.reason.c_str());
  if (!out_->submit_plan(c.scenario_yaml.c_str(), c.land_at_end))
    return end_upload(kMissionError, "mission: longer than the planner takes");
  state_ = State::kPlanning;
  deadline_us_ = now_us + kPlanTimeoutUs;
}

void MissionProtocol::on_plan_verdict(bool accepted, const char* reason) {
  if (state_ != State::kPlanning) return;  // a verdict on an upload already ended
  if (accepted) {
    stored_ = incoming_;
    stored_count_ = incoming_count_;
    return end_upload(kMissionAccepted, "");
  }
  char text[200];
  std::snprintf(text, sizeof text, "mission refused by the planner: %s", reason);
  end_upload(kMissionError, text);
}

void MissionProtocol::end_upload(uint8_t result, const char* reason) {
  out_->send_ack(partner_, result, kMissionTypeMission);
  if (result == kMissionAccepted) {
    ++stats_.uploads_accepted;
  } else {
    ++stats_.uploads_refused;
    out_->statustext(reason);
  }
  last_upload_partner_ = partner_;
  last_upload_result_ = result;
  last_upload_done_ = true;
  state_ = State::kIdle;
}

void MissionProtocol::on_request_list(const MissionRequestList& m, const MissionPartner& from,
                                      uint64_t now_us) {
  if (!admit(from, m.mission_type)) return;
  if (m.mission_type != kMissionTypeMission) {
    out_->send_ack(from, kMissionUnsupported, m.mission_type);
    return;
  }
  partner_ = from;
  out_->send_count(from, static_cast<uint16_t>(stored_count_));
  state_ = stored_count_ > 0 ? State::kSending : State::kIdle;
  deadline_us_ = now_us + kDownloadTimeoutUs;
}

void MissionProtocol::on_request(const MissionRequestInt& m, const MissionPartner& from,
                                 uint64_t now_us) {
  if (state_ != State::kSending || !(from == partner_)) {
    ++stats_.malformed;
    if (state_ != State::kIdle) admit(from, m.mission_type);  // denied: not its transaction
    return;
  }
  if (m.seq >= stored_count_) {
    ++stats_.malformed;
    out_->send_ack(from, kMissionInvalidSequence, kMissionTypeMission);
    state_ = State::kIdle;
    return;
  }
  MissionItemInt item = stored_[m.seq];
  item.seq = m.seq;
  item.target_system = from.system_id;
  item.target_component = from.component_id;
  item.mission_type = kMissionTypeMission;
  out_->send_item(from, item);
  deadline_us_ = now_us + kDownloadTimeoutUs;
}

void MissionProtocol::on_ack(const MissionAck& m, const MissionPartner& from) {
  if (!(from == partner_)) return;
  // The end of a download, or the ground station cancelling its upload.
  if (state_ == State::kSending || (state_ == State::kReceiving && m.type != kMissionAccepted))
    state_ = State::kIdle;
}

void MissionProtocol::on_clear_all(const MissionClearAll& m, const MissionPartner& from) {
  if (!admit(from, m.mission_type)) return;
  if (m.mission_type != kMissionTypeMission && m.mission_type != kMissionTypeAll) {
    out_->send_ack(from, kMissionUnsupported, m.mission_type);
    return;
  }
  stored_count_ = 0;
  state_ = State::kIdle;
  last_upload_done_ = false;
  out_->send_ack(from, kMissionAccepted, m.mission_type);
}

void MissionProtocol::tick(uint64_t now_us) {
  if (state_ == State::kIdle || now_us < deadline_us_) return;
  if (state_ == State::kReceiving && retries_ < kMaxRetries) {
    ++retries_;
    request_next(now_us);
    return;
  }
  if (state_ == State::kPlanning)
    return end_upload(kMissionError, "mission: no verdict from the planner");
  ++stats_.timeouts;
  if (state_ == State::kReceiving) {
    char text[80];
    std::snprintf(text, sizeof text, "mission upload: item %d not received, cancelled", next_seq_);
    end_upload(kMissionOperationCancelled, text);
    return;
  }
  state_ = State::kIdle;  // a download the ground station stopped asking for
}

}  // namespace apflight::mavlink
