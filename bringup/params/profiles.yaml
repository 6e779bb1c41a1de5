# Decision profiles (issue 29; docs/regulation.md): what each profile changes in the shipped params files.
# A scenario names its profile (`profile:`, else regulation); run_highway, run_headless, run_stack, drive and
# lc_sweep take --profile.  Keys are the nodes' own parameter names; values are validated by the node's
# dataclass like any params file.
#
# regulation: the shipped files as they are: UN R79's S_rear and R171's 3 m/s^2 for the target lane's rear
#   vehicle at the predicted marking crossing, R171's 1.5 m/s^2 lateral acceleration (A_max of T*) and 2 m/s^2
#   deceleration during the change (lc_maneuver's plan check, lc_mpc's moves); lc_mpc keeps its leads at 0.6 s
#   and at the distance to shed the closing speed at 2 m/s^2 (D50); a change is advised only if braking at 1.8 m/s^2
#   keeps the ego 0.6 s behind vehicle a, and while it is lc_acc's approach and following laws brake no harder (D51).
# thesis: the thesis's section 3.2 (TTC > 1 s, TIV > 0.5 s), A_max 0.2 g (eq. 4.1.34) and 0.3 g
#   longitudinal bounds (D31): the thesis reproduction (E1-E15, S1-S8, Tables 4.1/4.2).
regulation: {}
thesis:
  lc_maneuver:
    maneuver.profile: thesis
    maneuver.a_lat_max_mps2: 1.962
    maneuver.a_dec_mps2: -2.94
  lc_acc:
    acc.advised_brake_bound: false
  lc_mpc:
    mpc.a_min_mps2: -2.94
    mpc.brake_margin_mps2: 0.0
    mpc.h_min_s: 0.5
