"""Headless Chromium for the page's tests and bench: the OS's chromium and chromium-driver, driven by Selenium
(nothing downloaded; the README's test command installs the two packages when they are missing), and a
"person" that reads the page and presses its keys."""
from __future__ import annotations

import contextlib
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ARTIFACTS = Path(os.environ.get("LC_ARTIFACTS", REPO / "runs" / "artifacts"))
CHROMIUM = os.environ.get("LC_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("LC_CHROMEDRIVER", "/usr/bin/chromedriver")
#: LC_BROWSER_SLOWDOWN=4: the page's CPU 4x slower (DevTools' throttling), as on this machine at a third of its
#: speed, to see what the tests do there
SLOWDOWN = float(os.environ.get("LC_BROWSER_SLOWDOWN", "1"))
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-background-timer-throttling", "--disable-renderer-backgrounding", "--window-size=1500,800")
#: the understeer gradient of vehicle.yaml's car, m / L (b / Kf - a / Kr) [s^2/m]
UNDERSTEER_S2PM = 1569.0 / 2.72 * (1.37 / 59600.0 - 1.35 / 86600.0)
LEFT, RIGHT, ESC = "\ue012", "\ue014", "\ue00c"        # Selenium's ArrowLeft, ArrowRight, Escape


def missing() -> str | None:
    """Why the browser cannot start here, or None."""
    for path, pkg in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not (Path(path).is_file() or shutil.which(path)):
            return (f"{path} not found: the browser tests need the OS packages chromium and chromium-driver "
                    "(apt-get install chromium chromium-driver; the README's test command installs them)")
    return None


def chrome():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in FLAGS:
        opts.add_argument(a)
    d = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    if SLOWDOWN != 1.0:
        d.execute_cdp_cmd("Emulation.setCPUThrottlingRate", {"rate": SLOWDOWN})
    return d


def start(script: str, *args: str, timeout_s: float = 60.0) -> tuple[subprocess.Popen, str]:
    """bringup/<script> with ``args``; the process and the URL it printed (once its page is served).  The lines
    before it are in ``p.before``."""
    env = dict(os.environ)
    env.pop("ROS_DOMAIN_ID", None)
    p = subprocess.Popen([sys.executable, str(REPO / "bringup" / script), *args], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, cwd=REPO, env=env)
    p.before = []
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        line = p.stdout.readline()
        if "http://127.0.0.1:" in line:
            return p, line[line.index("http://"):].split()[0]
        if not line and p.poll() is not None:
            break
        p.before.append(line)
    p.kill()
    raise AssertionError(f"{script} printed no URL: {''.join(p.before)[-3000:]}")


@contextlib.contextmanager
def page(script: str, *args: str):
    """bringup/<script> with its page open in headless Chromium: (process, driver); both ended on the way out."""
    p, url = start(script, *args)
    d = chrome()
    try:
        d.get(url)
        yield p, d
    finally:
        with contextlib.suppress(Exception):       # a test may have closed the page itself
            d.quit()
        if p.poll() is None:
            p.kill()


def end_drive(p: subprocess.Popen, d) -> str:
    """Esc on the page (the person ends the run); what drive.py printed."""
    Person(d).press(ESC)
    return p.communicate(timeout=120)[0]


def wait_for(d, js: str, timeout_s: float = 60.0, every_s: float = 0.05):
    """Poll ``return <js>`` until it is truthy; its value."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        v = d.execute_script(f"return {js}")
        if v:
            return v
        time.sleep(every_s)
    raise AssertionError(f"the page never had {js} within {timeout_s:g} s")


class Person:
    """Steers the ego to a lane centre with the arrow keys, as someone watching the page would: a look at the
    frame, then the key towards the steering wheel angle a lateral-position loop asks for (held or released).

    Like a person, it knows what its hands did since what it sees: the frame is old by the time it is read (by
    the page's own clock, plus a tick on the way), so the wheel is carried forward over that age by the keys it
    held (the page's wheel: 0.3 rad/s towards the key's side, back to the centre when none is held), and the car
    by its lateral speed and yaw rate.  Without that, a busy machine that shows frames 0.5 s late made the loop
    steer on past the lane and off the road."""

    TICK_S = 0.05

    def __init__(self, d, wheelbase_m: float = 2.72, steering_ratio: float = 16.0):
        from selenium.webdriver.common.action_chains import ActionChains
        from lc_common.params import build, load_yaml
        from lc_web.controls import WebParams
        web = build(WebParams, load_yaml(str(REPO / "bringup" / "params" / "lc_web.yaml"), "lc_web"))
        self.steer_rate, self.steer_max = web.steer_rate_radps, web.steer_max_rad   # the bridge's own wheel
        self.d, self.L, self.ratio = d, wheelbase_m, steering_ratio
        self.chain = ActionChains
        self.held: list[tuple[float, str | None]] = [(time.monotonic(), None)]   # (since, key), newest last

    @property
    def down(self) -> str | None:
        """The key held now (None: none)."""
        return self.held[-1][1]

    def hold(self, key: str | None) -> None:
        if key == self.down:
            return
        a = self.chain(self.d)
        if self.down is not None:
            a.key_up(self.down)
        if key is not None:
            a.key_down(key)
        a.perform()
        self.held.append((time.monotonic(), key))
        del self.held[:-50]

    def press(self, key: str) -> None:
        self.chain(self.d).send_keys(key).perform()

    def wheel_now(self, wheel_seen: float, age_s: float) -> float:
        """The wheel now, from the one seen ``age_s`` ago and the keys held since."""
        now = time.monotonic()
        w, t = wheel_seen, now - age_s
        for k, (since, key) in enumerate(self.held):
            until = self.held[k + 1][0] if k + 1 < len(self.held) else now
            a, b = max(since, t), until
            if b <= a:
                continue
            step = self.steer_rate * (b - a)
            if key == LEFT:
                w = min(w + step, self.steer_max)
            elif key == RIGHT:
                w = max(w - step, -self.steer_max)
            else:
                w = max(w - step, 0.0) if w > 0 else min(w + step, 0.0)
        return w

    def steer_to(self, y_target: float, duration_s: float = 4.0, settle_s: float = 0.5,
                 timeout_s: float = 12.0) -> list[dict]:
        """Steer over to ``y_target`` along a minimum-jerk path of ``duration_s`` (as the planner's quintic), until
        the ego has been within 0.25 m of it with little lateral speed for ``settle_s`` of sim time; the frames
        seen."""
        seen, settled_since, t0, y0 = [], None, None, None
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            f, age_ms = self.d.execute_script("return [window.lc.frame, performance.now() - window.lc.frameAt]")
            seen.append(f)
            age = max(float(age_ms), 0.0) * 1e-3 + self.TICK_S
            if t0 is None:
                t0, y0 = f["t"], f["ego"]["y"]
            v, psi = max(f["ego"]["v"], 5.0), f["ego"]["psi"]
            wheel_seen = f["person"]["wheel_rad"] if f.get("person") else 0.0
            wheel = self.wheel_now(wheel_seen, age)
            k_turn = 1.0 / (self.L + UNDERSTEER_S2PM * v ** 2)         # curvature per road-wheel angle [1/m]
            psi_now = psi + v * k_turn * 0.5 * (wheel + wheel_seen) / self.ratio * age
            vy = v * math.sin(psi_now)
            y = f["ego"]["y"] + v * math.sin(0.5 * (psi + psi_now)) * age
            s = min(max((f["t"] + age - t0) / duration_s, 0.0), 1.0)
            dy = y_target - y0
            y_ref = y0 + dy * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
            vy_ref = dy * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / duration_s
            ay_ref = dy * (60 * s - 180 * s ** 2 + 120 * s ** 3) / duration_s ** 2
            ay = ay_ref + 1.2 * (y_ref - y) + 2.2 * (vy_ref - vy)
            # the wheel for ay in a steady turn of the understeering car (K_us v^2 doubles it at 25 m/s), 0.8 of it
            wheel_want = max(-0.35, min(0.35, 0.8 * ay / (v ** 2 * k_turn) * self.ratio))
            self.hold(LEFT if wheel_want > wheel + 0.01 else RIGHT if wheel_want < wheel - 0.01 else None)
            if s >= 1.0 and abs(y_target - f["ego"]["y"]) < 0.25 and abs(v * math.sin(psi)) < 0.15:
                settled_since = f["t"] if settled_since is None else settled_since
                if f["t"] - settled_since >= settle_s:
                    break
            else:
                settled_since = None
            time.sleep(0.02)
        self.hold(None)
        return seen
