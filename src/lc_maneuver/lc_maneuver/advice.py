"""What the driver is told, with hysteresis so the advice does not flicker.

A change is advised (level OK) once the machine has proposed a change to the same
side for ``on_s``; the advice is withdrawn (WARN, wait) only after no change has been
possible for ``off_s``.  While the driver signals towards a side whose gap is not safe,
the level is ERROR whatever the hysteresis says.
"""
from __future__ import annotations

from dataclasses import dataclass

from .fsm import Decision

OK, WARN, ERROR = 0, 1, 2


@dataclass
class AdviceFilter:
    on_s: float = 0.3
    off_s: float = 0.5
    advised_side: int = 0
    _since: float | None = None
    _lost: float | None = None
    _cand_side: int = 0

    def withdraw(self) -> None:
        """At once, without the off_s debounce: the inputs the advice rests on are invalid."""
        self.advised_side, self._since, self._lost = 0, None, None

    def update(self, t: float, dec: Decision, signalled_side: int, signalled: Decision | None) -> int:
        if dec.advised:
            self._lost = None
            if self._since is None or dec.side != self._cand_side:
                self._since, self._cand_side = t, dec.side
            if t - self._since >= self.on_s - 1e-9:
                self.advised_side = dec.side
        else:
            self._since = None
            if self.advised_side:
                self._lost = t if self._lost is None else self._lost
                if t - self._lost >= self.off_s - 1e-9:
                    self.advised_side, self._lost = 0, None
        if signalled_side and (signalled is None or not signalled.advised):
            return ERROR
        return OK if self.advised_side else WARN
