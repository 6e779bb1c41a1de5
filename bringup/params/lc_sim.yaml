# lc_sim: the plant. Units and ranges: src/lc_sim/lc_sim/node.py (SimParams).
lc_sim:
  ros__parameters:
    lateral_model: bicycle       # bicycle (eq. 2.1.3-2.1.4) | point_mass (eq. 2.1.2)
    tick_s: 0.05                 # [s] sensor and control period (20 Hz), a multiple of the scenario's dt_s
    ack_timeout_s: 2.0           # [s] wall-clock wait for /control/cmd of a tick before counting it late
    startup_timeout_s: 60.0      # [s] wall-clock wait for the graph to connect
    viz_period_s: 0.1            # [s] /viz/scene period
    answer_topics: /control/cmd,/maneuver/advice  # lock-step answers awaited every tick
