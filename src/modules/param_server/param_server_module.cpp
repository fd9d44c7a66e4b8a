// SPDX-License-Identifier: BSD-3-Clause
// param_server module: answers the offboard link's parameter requests (parameter_request, put
// on the bus by the DDS bridge) with parameter_value: a get by name or index, a set at run time
// (range enforced; while airborne only parameters declared in_flight in module.yaml), and a
// list of the whole table, a few per cycle so that the bus queue and the link keep up.
#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "commander/commander.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "param_server/param_reply.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::param_server {

class ParamServerModule final : public module::Module, public wq::WorkItem {
 public:
  static constexpr uint32_t kPollIntervalUs = 10000;  // 100 Hz
  // parameter_value holds 16 messages and the bridge drains it every millisecond.
  static constexpr int kListPerCycle = 8;

  ParamServerModule() : WorkItem("param_server", wq::QueueId::kLpDefault) {}
  const char* name() const override { return "param_server"; }

  bool start(const module::StartContext&) override { return ScheduleOnInterval(kPollIntervalUs); }
  void stop() override { ScheduleClear(); }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "param_server: %u requests, %u values set, %u refused\n", requests_, sets_,
                 refused_);
  }

 private:
  void Run() override {
    const uint64_t now = time::now_us();
    msg::ParameterRequest r{};
    while (request_sub_.update(&r)) {
      ++requests_;
      if (r.kind == msg::ParameterRequest::KIND_LIST) {
        list_sequence_ = r.sequence;
        list_next_ = 0;
        list_active_ = param::kParamCount > 0;
        continue;
      }
      bool changed = false;
      const msg::ParameterValue v = answer(r, airborne(), now, &changed);
      if (v.result != msg::ParameterValue::RESULT_ACCEPTED) ++refused_;
      if (changed) announce_change(now);
      value_pub_.publish(v);
    }
    for (int i = 0; list_active_ && i < kListPerCycle; ++i) {
      value_pub_.publish(describe(static_cast<param::Id>(list_next_), list_sequence_, now));
      list_active_ = ++list_next_ < param::kParamCount;
    }
  }

  bool airborne() {
    msg::CommanderStatus s{};
    commander_sub_.copy(&s);
    return commander::airborne_code(s.nav_state);
  }

  void announce_change(uint64_t now) {
    ++sets_;
    msg::ParameterUpdate u{};
    u.timestamp = now;
    u.instance = param::change_count();
    update_pub_.publish(u);
  }

  bool list_active_ = false;
  int list_next_ = 0;
  uint32_t list_sequence_ = 0;
  uint32_t requests_ = 0;
  uint32_t sets_ = 0;
  uint32_t refused_ = 0;
  bus::Subscription<msg::ParameterRequest> request_sub_{0};
  bus::Subscription<msg::CommanderStatus> commander_sub_{0};
  bus::Publication<msg::ParameterValue> value_pub_{0};
  bus::Publication<msg::ParameterUpdate> update_pub_{-1};
};

}  // namespace apflight::param_server

APFLIGHT_MODULE(param_server, apflight::param_server::ParamServerModule)
