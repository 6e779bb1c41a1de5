"""The lane change both lc_mpc test modules drive: thesis Table 4.1's request, its optimal plan and the MPC's
look-up reference of it."""
import numpy as np

from lc_mpc.core import Reference
from lc_planner.obstacle import Request, trajectory

REQ = Request(25.0, 28.0, 3.576, 101.0, 3.7, y0_m=1.85)       # thesis Table 4.1
TR = trajectory(REQ, 0.0, np.linspace(0, REQ.T_s, 201))
REF = Reference.from_arrays(TR.t, TR.x[0], TR.y[0], 28.0)
