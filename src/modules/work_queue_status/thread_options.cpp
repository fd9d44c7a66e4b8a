// SPDX-License-Identifier: BSD-3-Clause
#include "work_queue_status/thread_options.hpp"

#include <pthread.h>
#include <sched.h>

#include <cmath>

#include "param/param.hpp"

namespace apflight::work_queue_status {

wq::ThreadOptions thread_options_from_params(bool realtime) {
  wq::ThreadOptions opt;
  opt.realtime = realtime;
  opt.cpu[static_cast<int>(wq::QueueId::kRateCtrl)] = param::get_int(param::Id::WQ_CPU_RATE);
  opt.cpu[static_cast<int>(wq::QueueId::kEstimator)] = param::get_int(param::Id::WQ_CPU_EST);
  opt.cpu[static_cast<int>(wq::QueueId::kMpc)] = param::get_int(param::Id::WQ_CPU_MPC);
  opt.cpu[static_cast<int>(wq::QueueId::kLpDefault)] = param::get_int(param::Id::WQ_CPU_LP);
  opt.cpu[static_cast<int>(wq::QueueId::kLogger)] = param::get_int(param::Id::WQ_CPU_LOG);
  opt.cpu[static_cast<int>(wq::QueueId::kPlanner)] = param::get_int(param::Id::WQ_CPU_LP);
  return opt;
}

uint64_t inner_loop_period_us() {
  return static_cast<uint64_t>(std::lround(1e6 / param::get(param::Id::WQ_INNER_HZ)));
}

bool raise_to_driver_priority() {
  sched_param sp{};
  sp.sched_priority = wq::kQueueConfigs[0].rt_priority + 5;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
}

}  // namespace apflight::work_queue_status
