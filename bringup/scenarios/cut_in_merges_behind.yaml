name: cut_in_merges_behind
description: >
  Issue 30's cut_ins_careful collisions (12806c8: 3 of 1,000 runs, judged preventable): a car in the left
  lane 15 m behind the ego, 3 m/s slower, moves into the ego's lane behind it at 2 s once its own gap rule
  allows (nobody alongside, the ego ahead is not in the target lane's rear). The ego, at 30 m/s with its
  set speed 22 m/s, slows at its cruise law's bound. Scripted (the cutter keeps 27 m/s whatever is ahead),
  it strikes the ego from behind at 8.05 s: RSS blames the cutter's lateral move. R157's careful driver
  keeping its initial speed avoids it (the sweep's judge then); taking over the pedals where it perceives a
  risk (the judge now, docs/regulation.md) it is struck too. Here the cutter is driven by lc_acc's law
  (vehicles[].acc, family cut_ins_reactive), as a driver who merged behind a slower car would: it brakes
  for the ego, and the ego slows to its set speed with nobody hitting it.
duration_s: 14.0
dt_s: 0.01
seed: 0
profile: thesis            # nothing here is advised: the ego keeps its lane (--profile regulation: the same)
road: {lanes: 2, lane_width_m: 3.7}
ego: {lane: 0, x_m: 0.0, v_mps: 30.0, set_speed_mps: 22.0}
vehicles:
  - {lane: 1, x_m: -15.0, v_mps: 27.0, to_lane: 0, lane_change_at_s: 2.0, lane_change_s: 3.0,
     gap_rule: {time_gap_s: 1.0, decel_mps2: 3.0}, acc: {time_gap_s: 1.5, set_speed_mps: 27.0}}   # the cutter
driver: {lane_change: never}
expect:
  no_collision: true
  final_lane: 0
  acc_states: [CRUISE]       # nothing ahead: the ego only slows to its set speed
  min_accel_mps2: -3.5       # ISO 15622's comfort bound: no emergency braking
