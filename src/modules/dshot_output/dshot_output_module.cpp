// SPDX-License-Identifier: BSD-3-Clause
// dshot_output: motor_thrust -> DShot600 frames, on the rate_ctrl queue at the same instant.
// The SITL backend publishes the frames on dshot_frames for the plant; a board backend hands
// dshot::encode_spi_bitstream() output to its DMA.
#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "dshot/motor_output.hpp"
#include "module/module.hpp"
#include "time/clock.hpp"
#include "vehicle/vehicle_params.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::dshot_output {

class DshotOutput final : public module::Module, public wq::WorkItem {
 public:
  DshotOutput() : WorkItem("dshot_output", wq::QueueId::kRateCtrl) {}
  const char* name() const override { return "dshot_output"; }

  bool start(const module::StartContext&) override {
    dshot::MotorOutputConfig c;
    c.curve = vehicle::motor_curve();
    c.idle_throttle = vehicle::idle_throttle();
    if (!output_.configure(c)) {
      std::fprintf(stderr, "dshot_output: invalid motor curve or idle throttle\n");
      return false;
    }
    return ScheduleOnPublish(bus::topic_storage<msg::MotorThrust>(), 0);
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "dshot_output: %u demands clamped\n", clamped_);
  }

 private:
  void Run() override {
    msg::MotorThrust am{};
    if (!motors_sub_.update(&am)) return;
    std::array<double, dshot::kNumMotors> thrust{};
    for (int i = 0; i < dshot::kNumMotors; ++i) thrust[i] = static_cast<double>(am.thrust_n[i]);
    const dshot::MotorOutputReport r = output_.update(thrust, am.armed);
    clamped_ = r.nonfinite_count + r.out_of_range_count;
    msg::DshotFrames f{};
    f.timestamp = time::now_us();
    f.clamp_count = clamped_;
    for (int i = 0; i < dshot::kNumMotors; ++i) f.frame[i] = r.frames[i];
    frames_pub_.publish(f);
  }

  dshot::MotorOutput output_;
  uint32_t clamped_ = 0;
  bus::Subscription<msg::MotorThrust> motors_sub_{0};
  bus::Publication<msg::DshotFrames> frames_pub_{0};
};

}  // namespace apflight::dshot_output

APFLIGHT_MODULE(dshot_output, apflight::dshot_output::DshotOutput)
