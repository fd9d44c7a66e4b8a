// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/hitl_flight.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "apflight_sitl/crash_check.hpp"
#include "apflight_sitl/flight_metrics.hpp"
#include "apflight_sitl/hitl_ground_station.hpp"
#include "apflight_sitl/hitl_operator.hpp"
#include "hitl/hil_budget.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "trajectory/flight_phases.hpp"
#include "work_queue/run_stats.hpp"
#include "work_queue_status/thread_options.hpp"

namespace apflight::sitl_app {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

// The injected gaps, timed from the first hold.
class GapSchedule {
 public:
  explicit GapSchedule(const std::vector<SensorGap>& gaps) : gaps_(gaps) {}
  bool in_gap(uint64_t hold_start_us, uint64_t now_us) const {
    if (hold_start_us == 0) return false;
    const double t = static_cast<double>(now_us - hold_start_us) * 1e-6;
    for (const SensorGap& g : gaps_) {
      if (t >= g.at_s && t < g.at_s + g.duration_s) return true;
    }
    return false;
  }

 private:
  std::vector<SensorGap> gaps_;
};

// The plant's truth every 10 ms, for the tracking error once the mission's timing is known.
struct TruthSample {
  uint64_t t_us;
  Eigen::Vector3d position_ned_m;
  double beta_rad, alpha_rad, airspeed_mps, speed_mps;
};

struct HitlRun {
  FlightMetrics metrics;
  // Per mission waypoint, while the mission is flown: the closest distance, and the closest in
  // the horizontal box norm (max of |north|, |east|) the planner's waypoint boxes use.
  std::vector<double> closest_m, closest_box_m;
  std::vector<TruthSample> truth;
  wq::MicrosHistogram wake_late;
  uint64_t t_start_us = 0;
  uint64_t t_us = 0;
  uint64_t first_hold_us = 0;
  std::string failure;
};

// Tracking during the hold (every 10 ms), the crash check all along.
void observe(const HitlFlightOptions& o, const HitlOperator& op, sitl::SitlVehicle& vehicle,
             HitlRun& run) {
  const sitl::PlantState& ps = vehicle.plant().state();
  const sitl::PlantOutputs& po = vehicle.outputs();
  const bool airborne = op.phase() == HitlPhase::kHold;
  if (const char* crash = crash_reason(ps, po, airborne)) run.metrics.mark_crash(crash);
  if (op.flying_mission()) {
    for (std::size_t i = 0; i < o.waypoints.size(); ++i) {
      const Eigen::Vector3d d = ps.position_ned_m - o.waypoints[i].position_ned_m;
      run.closest_m[i] = std::min(run.closest_m[i], d.norm());
      run.closest_box_m[i] =
          std::min(run.closest_box_m[i], std::max(std::fabs(d.x()), std::fabs(d.y())));
    }
  }
  if (op.holding() && (run.t_us - run.t_start_us) % 10000 == 0) {
    const double tt = static_cast<double>(run.t_us - op.hold_start_us()) * 1e-6;
    if (tt <= o.hold_s)
      run.metrics.add_tracking(tt, ps.position_ned_m, o.hover_point_ned_m, po.air.beta_rad,
                               po.air.alpha_rad, po.air.airspeed_mps, ps.velocity_ned_mps.norm());
  }
}

void record_truth(sitl::SitlVehicle& vehicle, HitlRun& run) {
  if ((run.t_us - run.t_start_us) % 10000 != 0) return;
  const sitl::PlantState& ps = vehicle.plant().state();
  const sitl::PlantOutputs& po = vehicle.outputs();
  if (const char* crash = crash_reason(ps, po, false)) run.metrics.mark_crash(crash);
  run.truth.push_back({run.t_us, ps.position_ned_m, po.air.beta_rad, po.air.alpha_rad,
                       po.air.airspeed_mps, ps.velocity_ned_mps.norm()});
}

// The truth against the trajectory the board flew, from its mission start.
void track_mission(const HitlGroundStation& gs, HitlRun& run) {
  uint64_t start_mono_us = 0;
  trajectory::PolyTrajectory flown;
  if (!gs.mission(&start_mono_us, &flown)) return;
  // This process's clock (the plant's time) against the monotonic one.
  const int64_t mono_minus_sim_us =
      static_cast<int64_t>(gcs::monotonic_us()) - static_cast<int64_t>(time::now_us());
  const uint64_t start_us =
      static_cast<uint64_t>(static_cast<int64_t>(start_mono_us) - mono_minus_sim_us);
  run.metrics.set_phases(trajectory::flight_phase_times(flown), flown.total_duration_s());
  for (const TruthSample& s : run.truth) {
    if (s.t_us < start_us) continue;
    const double tt = static_cast<double>(s.t_us - start_us) * 1e-6;
    if (tt > flown.total_duration_s()) break;
    run.metrics.add_tracking(tt, s.position_ned_m, flown.position(tt), s.beta_rad, s.alpha_rad,
                             s.airspeed_mps, s.speed_mps);
  }
}

void fly(const HitlFlightOptions& o, PlantLink& link, HitlOperator* op, const HitlGroundStation* gs,
         sitl::SitlVehicle& vehicle, HitlRun& run) {
  const GapSchedule gaps(o.gaps);
  const uint64_t dt_us = vehicle.step_us();
  run.t_start_us = (time::now_us() / 10000 + 2) * 10000;  // a 10 ms grid (tracking samples)
  const uint64_t board_deadline_us = run.t_start_us + static_cast<uint64_t>(o.board_wait_s * 1e6);
  const uint64_t max_us = run.t_start_us + static_cast<uint64_t>(o.max_s * 1e6);
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  uint64_t next_progress_us = 0;
  for (run.t_us = run.t_start_us; run.t_us <= max_us && !g_stop; run.t_us += dt_us) {
    time::sleep_until_us(run.t_us);
    run.wake_late.add(time::age_us(run.t_us, time::now_us()));
    vehicle.publish_sensors(run.t_us);
    const uint64_t hold_us = op != nullptr ? op->hold_start_us() : 0;
    link.send_samples(run.t_us, gaps.in_gap(hold_us, run.t_us));
    link.receive(run.t_us);
    vehicle.apply_actuators(run.t_us);
    if (!link.board_heard() && run.t_us > board_deadline_us) {
      run.failure = "no frame from the board within the wait";
      break;
    }
    if (op != nullptr) {
      op->step(run.t_us);
      observe(o, *op, vehicle, run);
      if (op->finished()) break;
    } else if (gs != nullptr) {
      record_truth(vehicle, run);
      if (gs->finished()) break;
    }
    if (!vehicle.step()) {
      run.metrics.mark_crash(std::string("plant integration failed: ") + vehicle.plant().error());
    }
    if (run.metrics.crashed()) break;
    if (tty && run.t_us >= next_progress_us) {
      next_progress_us = run.t_us + 250000;
      std::fprintf(stderr, "\r  t %6.1f s  %-10s  alt %5.1f m  err %5.2f m   ",
                   static_cast<double>(run.t_us - run.t_start_us) * 1e-6,
                   op ? to_string(op->phase()) : "offboard",
                   -vehicle.plant().state().position_ned_m.z(), run.metrics.last_error_m());
    }
  }
  if (tty) std::fprintf(stderr, "\n");
}

bool flight_ok(const HitlRun& run, const HitlOperator* op, const HitlGroundStation* gs,
               const PlantLinkStats& s) {
  const bool flown = op != nullptr   ? op->phase() == HitlPhase::kDone
                     : gs != nullptr ? gs->summary().value("ok", false)
                                     : true;
  return run.failure.empty() && flown && !run.metrics.crashed() && s.commands > 0 &&
         s.commands_rejected == 0 && s.commands_stale == 0;
}

// How close the vehicle came to each point of the route. The planned trajectory passes through
// each point's box (its corridor half-width, axis-aligned); a vehicle that tracks it within the
// missions' 1 m MaxAE bound passes within that much more.
nlohmann::json mission_json(const HitlFlightOptions& o, const HitlRun& run) {
  nlohmann::json points = nlohmann::json::array();
  constexpr double kTrackingBound_m = 1.0;
  auto finite_or = [](double v) { return std::isfinite(v) ? v : -1.0; };
  int within = 0;
  for (std::size_t i = 0; i < o.waypoints.size(); ++i) {
    const bool in = run.closest_box_m[i] <= o.waypoints[i].corridor_half_width_m + kTrackingBound_m;
    within += in ? 1 : 0;
    points.push_back({{"closest_m", finite_or(run.closest_m[i])},
                      {"closest_box_m", finite_or(run.closest_box_m[i])},
                      {"corridor_half_width_m", o.waypoints[i].corridor_half_width_m},
                      {"within", in}});
  }
  return {{"waypoints", points}, {"within_corridor", within}, {"items_uploaded", o.mission.size()}};
}

void print_report(const nlohmann::json& j) {
  const auto& l = j["link"];
  std::printf("\napflight-sitl --hitl: %s %s\n", j["flight"].get<std::string>().c_str(),
              j["ok"].get<bool>() ? "flown" : "FAILED");
  std::printf("  tracking: RMSE %.3f m, MaxAE %.3f m over %.1f s\n", j["rmse_m"].get<double>(),
              j["maxae_m"].get<double>(), j["tracking_s"].get<double>());
  if (j.contains("mission")) {
    const auto& m = j["mission"];
    std::printf(
        "  mission: %zu items uploaded over the link; %d of %zu waypoints passed within "
        "their box and 1 m (closest horizontally",
        m["items_uploaded"].get<std::size_t>(), m["within_corridor"].get<int>(),
        m["waypoints"].size());
    for (const auto& w : m["waypoints"]) std::printf(" %.2f", w["closest_box_m"].get<double>());
    std::printf(" m)\n");
  }
  for (const char* p : {"forward_transition", "level", "backward_transition"}) {
    if (j["phases"][p]["rmse_m"].get<double>() > 0.0)
      std::printf("    %-20s RMSE %.3f m, MaxAE %.3f m\n", p,
                  j["phases"][p]["rmse_m"].get<double>(), j["phases"][p]["maxae_m"].get<double>());
  }
  std::printf("  to the board: %llu HIL_SENSOR, %llu HIL_GPS, %.0f bytes/s, %llu send failures\n",
              l["to_board"]["hil_sensor"].get<unsigned long long>(),
              l["to_board"]["hil_gps"].get<unsigned long long>(),
              l["to_board"]["bytes_per_s"].get<double>(),
              l["to_board"]["send_failures"].get<unsigned long long>());
  std::printf(
      "  from the board: %llu HIL_ACTUATOR_CONTROLS, %.0f bytes/s, %llu bad checksum, "
      "%llu rejected, %llu from stale samples\n",
      l["from_board"]["hil_actuator_controls"].get<unsigned long long>(),
      l["from_board"]["bytes_per_s"].get<double>(),
      l["from_board"]["bad_checksum"].get<unsigned long long>(),
      l["from_board"]["rejected"].get<unsigned long long>(),
      l["from_board"]["stale"].get<unsigned long long>());
  if (l.contains("load"))
    std::printf("  link load: %.1f %% of %d baud (busier direction)\n",
                100.0 * l["load"].get<double>(), l["baud"].get<int>());
  std::printf("  sample -> command round trip: p50 %.0f us, p99 %.0f us, max %llu us\n",
              l["round_trip_us"]["p50"].get<double>(), l["round_trip_us"]["p99"].get<double>(),
              l["round_trip_us"]["max"].get<unsigned long long>());
  if (j.contains("failure"))
    std::printf("  FAILURE: %s\n", j["failure"].get<std::string>().c_str());
}

}  // namespace

int run_hitl(const HitlFlightOptions& o, sitl::SitlVehicle& vehicle) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  PlantLink link;
  std::string err;
  // The board sends nothing computed from a sample older than HIL_GAP_MS; its command's way
  // back and this side's 0.5 ms step add at most kReturnAllowanceUs before it is seen here.
  constexpr uint64_t kReturnAllowanceUs = 5000;
  const uint64_t stale_after_us =
      static_cast<uint64_t>(param::get(param::Id::HIL_GAP_MS) * 1e3) + kReturnAllowanceUs;
  if (!link.open(o.link, o.baud, stale_after_us, &err)) {
    std::fprintf(stderr, "apflight-sitl: --hitl: %s\n", err.c_str());
    return 2;
  }
  if (!link.link().is_udp()) {
    // A serial line too slow for the sensor stream cannot fly: refused before anything starts.
    const double rate_hz = 1e6 / static_cast<double>(work_queue_status::inner_loop_period_us());
    // The board's telemetry as this side's MAV_RATE_* set it (the same defaults as the board's).
    const hitl::HilBudget b =
        hitl::hil_budget({rate_hz, 10.0, rate_hz, mavlink::configured_stream_rates_hz()}, o.baud);
    std::printf(
        "apflight-sitl: HITL link at %d baud: to the board %.0f, to the simulator %.0f of "
        "%.0f bytes/s (%.0f %%)\n",
        o.baud, b.to_board.needed_bytes_per_s, b.to_simulator.needed_bytes_per_s,
        b.to_board.capacity_bytes_per_s, 100.0 * b.worst_load());
    if (!b.fits()) {
      std::fprintf(stderr,
                   "apflight-sitl: --hitl: %d baud cannot carry the HIL stream (%.0f %% of it); "
                   "raise HIL_SER_BAUD on both ends\n",
                   o.baud, 100.0 * b.worst_load());
      return 2;
    }
  }
  if (!link.link().pty_slave().empty()) {
    // The board's end: written where a script finds it, then announced.
    std::ofstream(o.out + "/hitl_device") << link.link().pty_slave() << "\n";
    std::printf("apflight-sitl: HITL pty %s (apflight --hitl %s)\n",
                link.link().pty_slave().c_str(), link.link().pty_slave().c_str());
    std::fflush(stdout);
  }
  const bool ground_station = o.scripted && o.dds_domain >= 0;
  const bool operator_flies = o.scripted && !ground_station;
  HitlOperator op;
  HitlGroundStation gs;
  HitlOperatorOptions oo;
  oo.home_altitude_m = param::get(param::Id::MAV_HOME_ALT);
  oo.takeoff_height_m = -o.hover_point_ned_m.z();
  oo.hold_s = o.hold_s;
  oo.mission = o.mission;
  oo.mission_duration_s = o.mission_duration_s;
  if (operator_flies) {
    op.open(oo, &link.link());
    link.set_frame_sink(&op);
  }
  if (ground_station && !gs.start(o.dds_domain, o.trajectory, o.board_wait_s, &err)) {
    std::fprintf(stderr, "apflight-sitl: --hitl ground station: %s\n", err.c_str());
    return 2;
  }
  // The simulator is the board's hardware: its sensors run above the board's work queues, its
  // memory locked (no page fault pauses the samples).
  mlockall(MCL_CURRENT | MCL_FUTURE);
  if (!work_queue_status::raise_to_driver_priority())
    std::fprintf(stderr, "apflight-sitl: warning: SCHED_FIFO refused for the simulator thread\n");
  HitlRun run;
  run.closest_m.assign(o.waypoints.size(), std::numeric_limits<double>::infinity());
  run.closest_box_m = run.closest_m;
  run.truth.reserve(static_cast<std::size_t>(o.max_s * 100.0) + 1);
  fly(o, link, operator_flies ? &op : nullptr, ground_station ? &gs : nullptr, vehicle, run);
  gs.join();
  if (ground_station) track_mission(gs, run);
  if (run.failure.empty() && operator_flies && !op.failure().empty()) run.failure = op.failure();
  if (run.failure.empty() && ground_station && !gs.summary().value("ok", false))
    run.failure = "ground station: " + gs.summary().value("failure", std::string("failed"));
  const double elapsed_s = static_cast<double>(run.t_us - run.t_start_us) * 1e-6;
  const bool ok =
      flight_ok(run, operator_flies ? &op : nullptr, ground_station ? &gs : nullptr, link.stats());
  nlohmann::json j = run.metrics.to_json();
  j["ok"] = ok;
  j["mode"] = "hitl";
  j["flight"] = ground_station                         ? "trajectory"
                : operator_flies && !o.mission.empty() ? "mission"
                : operator_flies                       ? "hover"
                                                       : "offboard";
  if (!o.waypoints.empty()) j["mission"] = mission_json(o, run);
  if (ground_station) j["ground_station"] = gs.summary();
  j["link"] = link.to_json(elapsed_s);
  j["sim_s"] = elapsed_s;
  j["tracking_s"] = static_cast<double>(run.metrics.whole().n) * 0.01;
  j["simulator_wake_late_us"] = {{"p50", run.wake_late.quantile_us(0.5)},
                                 {"p99", run.wake_late.quantile_us(0.99)},
                                 {"max", run.wake_late.max_us()}};
  nlohmann::json gaps = nlohmann::json::array();
  for (const SensorGap& g : o.gaps)
    gaps.push_back({{"at_s", g.at_s}, {"duration_s", g.duration_s}});
  j["sensor_gaps"] = gaps;
  if (operator_flies) j["operator"] = op.to_json();
  if (!run.failure.empty()) j["failure"] = run.failure;
  if (run.metrics.crashed()) j["failure"] = "crashed: " + run.metrics.crash_reason();
  std::ofstream(o.out + "/metrics.json") << j.dump(2) << "\n";
  print_report(j);
  std::printf("  results in %s\n", o.out.c_str());
  return ok ? 0 : 1;
}

}  // namespace apflight::sitl_app
