# lc_web: the page's bridge (bringup/drive.py). Units and ranges: src/lc_web/lc_web/controls.py (WebParams).
# Also reads road.yaml. Bringup sets tick_s (lc_sim's) and port (--port).
lc_web:
  ros__parameters:
    port: 8765                  # TCP port of the page, on 127.0.0.1 only
    steer_rate_radps: 0.3       # [rad/s] steering wheel speed while a steer key is held, and back to the centre
    steer_max_rad: 0.5          # [rad] steering wheel angle of a held key or a full gamepad axis (1.8 deg at the wheels)
    axis_deadzone: 0.05         # a gamepad axis within this of 0 is the centre
    set_speed_step_mps: 1.0     # [m/s] set speed change per press
    set_speed_max_mps: 40.0     # [m/s] the highest set speed the keys select
    stall_s: 0.2                # [s] the page silent this long: neutral input (no steering, indicators off)
    cancel_wheel_rad: 0.05      # [rad] the indicator cancels itself in its lane once the wheel is within this
    wait_for_page: true         # lc_sim starts t = 0 only once a page is connected
