# SPDX-License-Identifier: BSD-3-Clause
# Bus topics carried by the DDS bridge (src/modules/dds_bridge), like PX4's dds_topics.yaml.
# tools/dds_topics_gen.py turns this file into the bridge's topic table; no bridge code is
# written per topic. DDS names follow ROS 2: rt/<namespace>/fmu/out/<topic> (vehicle -> ground)
# and rt/<namespace>/fmu/in/<topic> (ground -> vehicle), type apflight_msgs::msg::dds_::<Name>_.
#
# qos profiles:
#   telemetry  best-effort, volatile, keep-last 1: the newest sample is all that matters
#   event      reliable, volatile, keep-last 16: every sample, in order (acks, log messages)
#   command    reliable, volatile, keep-last 8: offboard commands
#   state      reliable, transient-local, keep-last 1: the active trajectory; a late joiner gets it
# rate_hz: the most samples per second (vehicle time) written to DDS; 0 writes every message.
publications:
  - {topic: vehicle_state, rate_hz: 50, qos: telemetry}
  - {topic: commander_status, rate_hz: 10, qos: telemetry}
  - {topic: estimator_status, rate_hz: 5, qos: telemetry}
  - {topic: aero_estimate, rate_hz: 10, qos: telemetry}
  - {topic: wind_estimate, rate_hz: 10, qos: telemetry}
  - {topic: mpc_status, rate_hz: 10, qos: telemetry}
  - {topic: mpc_timing, rate_hz: 10, qos: telemetry}
  - {topic: battery_status, rate_hz: 1, qos: telemetry}
  - {topic: dds_bridge_status, rate_hz: 0, qos: event}
  - {topic: vehicle_command_ack, rate_hz: 0, qos: event}
  - {topic: log_message, rate_hz: 0, qos: event}
  - {topic: trajectory, rate_hz: 0, qos: state}
  - {topic: parameter_value, rate_hz: 0, qos: event}
  - {topic: mission_ack, rate_hz: 0, qos: event}
subscriptions:
  - {topic: vehicle_command, qos: command}
  - {topic: trajectory, qos: state}
  - {topic: parameter_request, qos: command}
  - {topic: mission_request, qos: command}
