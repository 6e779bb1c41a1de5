name: lane_keeping_wander
description: >
  Ten minutes of lane keeping with a driver who wanders 0.3 m off the lane centre (issue 31's
  false alarms): three lanes, the ego in the middle one at its set speed, traffic in both side
  lanes, no slower car ahead and no change. No lane change may be seen in the lateral motion.
duration_s: 600.0
dt_s: 0.01
seed: 5
road: {lanes: 3, lane_width_m: 3.7}
ego: {lane: 1, x_m: 0.0, v_mps: 27.0, set_speed_mps: 27.0}
vehicles:
  - {lane: 0, x_m: 40.0, v_mps: 27.0}
  - {lane: 2, x_m: -30.0, v_mps: 27.0}
driver: {lane_change: never, wander_m: 0.3}
sensor: {noise_pos_m: 0.1, noise_vel_mps: 0.05}
expect:
  no_collision: true
  lane_changes: 0
  final_lane: 1
  acc_states: [CRUISE]
