"""The ego vehicle's description, the one source of vehicle information for every node
(``bringup/params/vehicle.yaml``, parameters ``vehicle.*``): the plant (lc_sim), the force
conversion of lc_acc, the MPC model of lc_mpc and the body size every gap is measured with.
Table 2.1 of the thesis plus the longitudinal terms of eq. 2.1.1 (m x'' + b x' = c u) and
eq. 5.1.1 (alpha = b).
"""
from __future__ import annotations

from dataclasses import dataclass

from .params import param


@dataclass(frozen=True)
class VehicleParams:
    """Ego vehicle: Table 2.1 (OSU vehicle) plus the longitudinal terms of eq. 2.1.1."""

    mass_kg: float = param(1569.0, "kg", 100.0, 50000.0, "m, total mass (Table 2.1)")
    a_m: float = param(1.35, "m", 0.1, 10.0, "a, CG to front axle (Table 2.1)")
    b_m: float = param(1.37, "m", 0.1, 10.0, "b, CG to rear axle (Table 2.1)")
    iz_kgm2: float = param(272.4, "kg m^2", 1.0, 1e6, "Iz, yaw inertia (Table 2.1; see D2)")
    kf_n_per_rad: float = param(5.96e4, "N/rad", 1e3, 1e7, "k_f, front cornering stiffness (Table 2.1)")
    kr_n_per_rad: float = param(8.66e4, "N/rad", 1e3, 1e7, "k_r, rear cornering stiffness (Table 2.1)")
    damping_n_s_per_m: float = param(25.0, "N s/m", 0.0, 1e4, "b of eq. 2.1.1, lumped road/air friction")
    transmission_c: float = param(1.0, "", 0.1, 10.0, "c of eq. 2.1.1, transmission coefficient")
    steering_ratio: float = param(16.0, "", 1.0, 40.0, "steering wheel angle / front wheel angle")
    length_m: float = param(4.8, "m", 2.0, 25.0, "body length, bumper to bumper (gaps are measured between bumpers)")
    width_m: float = param(1.8, "m", 1.0, 3.5, "body width")

    @property
    def wheelbase_m(self) -> float:
        return self.a_m + self.b_m

    @property
    def understeer_s2_per_m(self) -> float:
        """K of the steady-state yaw gain r/delta = v / (L + K v^2) of the linear bicycle."""
        return self.mass_kg / self.wheelbase_m * (self.b_m / self.kf_n_per_rad - self.a_m / self.kr_n_per_rad)
