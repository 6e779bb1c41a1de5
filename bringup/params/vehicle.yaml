# The ego vehicle, shared by every node that models it (lc_sim plant, lc_acc force
# conversion, lc_mpc model): thesis Table 2.1 plus the terms of eq. 2.1.1.
# Units and ranges: lc_common/vehicle.py (VehicleParams).
/**:
  ros__parameters:
    vehicle:
      mass_kg: 1569.0            # m [kg], Table 2.1
      a_m: 1.35                  # CG to front axle [m], Table 2.1
      b_m: 1.37                  # CG to rear axle [m], Table 2.1
      iz_kgm2: 272.4             # yaw inertia [kg m^2], Table 2.1 (see docs/thesis-deviations.md D2)
      kf_n_per_rad: 59600.0      # front cornering stiffness [N/rad], Table 2.1
      kr_n_per_rad: 86600.0      # rear cornering stiffness [N/rad], Table 2.1
      damping_n_s_per_m: 25.0    # b of eq. 2.1.1 [N s/m]
      transmission_c: 1.0        # c of eq. 2.1.1 [-]
      steering_ratio: 16.0       # steering wheel / front wheel angle [-]
      length_m: 4.8              # body length [m] (run_highway: the scenario's ego.length_m)
      width_m: 1.8               # body width [m] (run_highway: the scenario's ego.width_m)
