// lc_highway's page: the bird's-eye view, the cluster and the advice of one frame per tick (lc_web.scene),
// and, when driving, the person's keys or gamepad to the bridge (lc_web.controls). No library, nothing fetched
// from elsewhere. window.lc holds what a test reads: the frame shown, frames drawn, frame rate.
"use strict";
// lc.pressed: the wall time [ms since the epoch] of the last press (bench/bench_drive.py); lc.frameAt: when the
// frame shown arrived [performance.now() ms] (the tests' person: how old what it sees is); lc.beatGapMs: the
// longest time between two heartbeats the page sent (over the bridge's 0.2 s it goes neutral: a page too slow)
const lc = window.lc = { frame: null, frames: 0, drawn: 0, fps: 0, mode: null, ended: false, sent: 0, pressed: 0,
                         frameAt: 0, beatGapMs: 0 };
const $ = (id) => document.getElementById(id);
const canvas = $("road"), g = canvas.getContext("2d");
const BEHIND_M = 30, AHEAD_M = 100, LATERAL = 1.6;
let ws = null, road = { lanes: 2, lane_width_m: 3.7 };

// ---- drawing ----------------------------------------------------------------------------------------------
function fmt(v, unit, nd = 1) { return v === null || v === undefined ? "-" : `${v.toFixed(nd)} ${unit}`; }

// A frame is drawn once, when it arrives (one per tick, 20 Hz): redrawing the same frame at the display's rate
// took the main thread from the heartbeat on a slow machine (headless Chromium draws in software).
let drawPending = false;
function drawSoon() { if (!drawPending) { drawPending = true; requestAnimationFrame(draw); } }

function draw() {
  drawPending = false;
  const f = lc.frame;
  const W = canvas.width, H = canvas.height;
  g.fillStyle = "#3a3d40"; g.fillRect(0, 0, W, H);
  if (!f) return;
  const sx = W / (BEHIND_M + AHEAD_M), sy = sx * LATERAL;
  const roadW = f.road.lanes * f.road.lane_width_m;
  const y0 = H / 2 + (roadW / 2) * sy;                      // screen y of the road's right edge (y = 0)
  const X = (x) => (x - f.ego.x + BEHIND_M) * sx, Y = (y) => y0 - y * sy;
  g.fillStyle = "#55585c"; g.fillRect(0, Y(roadW), W, roadW * sy);
  g.strokeStyle = "#f2f2f2"; g.lineWidth = 2;
  for (let k = 0; k <= f.road.lanes; k++) {                 // edges solid, lane lines dashed (moving with x)
    const y = Y(k * f.road.lane_width_m);
    g.setLineDash(k === 0 || k === f.road.lanes ? [] : [18, 22]);
    g.lineDashOffset = (f.ego.x * sx) % 40;
    g.beginPath(); g.moveTo(0, y); g.lineTo(W, y); g.stroke();
  }
  g.setLineDash([]);
  const path = (pts, colour, dots) => {
    if (!pts || pts.length < 2) return;
    g.strokeStyle = g.fillStyle = colour; g.lineWidth = 3;
    if (dots) { for (const [x, y] of pts) { g.beginPath(); g.arc(X(x), Y(y), 3, 0, 7); g.fill(); } return; }
    g.beginPath(); pts.forEach(([x, y], i) => (i ? g.lineTo(X(x), Y(y)) : g.moveTo(X(x), Y(y)))); g.stroke();
  };
  path(f.plan, "#4be37a", false);
  path(f.prediction, "#ffa23c", true);
  const car = (x, y, psi, len, wid, colour, label) => {
    g.save(); g.translate(X(x), Y(y)); g.rotate(-Math.atan(Math.tan(psi) * LATERAL));
    g.fillStyle = colour; g.fillRect(-len / 2 * sx, -wid / 2 * sy, len * sx, wid * sy);
    g.fillStyle = "#222"; g.fillRect(len / 2 * sx - 6, -wid / 2 * sy + 3, 4, wid * sy - 6);   // the windscreen
    g.restore();
    g.fillStyle = "#fff"; g.font = "12px system-ui"; g.textAlign = "center";
    g.fillText(label, Math.max(30, Math.min(W - 30, X(x))), Y(y) - wid / 2 * sy - 5);   // a label stays on screen
  };
  for (const v of f.vehicles) {
    if (v.x < f.ego.x - BEHIND_M - 10 || v.x > f.ego.x + AHEAD_M + 10) continue;
    car(v.x, v.y, 0, v.length, v.width, "#c9c9c9", `${(v.v * 3.6).toFixed(0)} km/h`);
  }
  car(f.ego.x, f.ego.y, f.ego.psi, f.ego.length, f.ego.width, "#3d8bfd", `you ${(f.ego.v * 3.6).toFixed(0)}`);
  lc.drawn++;
}

function show(f) {
  lc.frame = f; lc.frames++; lc.frameAt = performance.now();
  drawSoon();
  $("clock").textContent = `t = ${f.t.toFixed(2)} s`;
  const k = f.cluster;
  $("speed").innerHTML = `${k.v_kmh.toFixed(0)} <small>km/h</small>`;
  $("set").textContent = fmt(k.set_kmh, "km/h", 0);
  $("acc").textContent = k.acc_state ? `${k.acc_state} (${k.acc_source})` : "-";
  $("tgap").textContent = fmt(k.time_gap_s, "s");
  $("lead").textContent = fmt(k.lead_gap_m, "m");
  $("leadtg").textContent = fmt(k.lead_time_gap_s, "s", 2);
  const d = f.driver;
  $("indl").classList.toggle("on", !!(d && d.left)); $("indr").classList.toggle("on", !!(d && d.right));
  $("wheel").textContent = d ? `${(d.steer_rad * 57.2958).toFixed(0)} deg` : "-";
  for (const side of ["left", "right"]) {
    const a = f.arrows[side], el = $(`arrow-${side}`);
    el.className = `arrow ${a.colour}`; el.dataset.colour = a.colour;
    el.dataset.tNs = f.advice ? String(f.advice.t_ns) : "";
    el.querySelector(".text").textContent = a.text; el.querySelector(".detail").textContent = a.detail;
  }
  const w = $("words"), adv = f.advice;
  w.textContent = adv ? adv.words : "";
  w.dataset.state = adv ? adv.state : ""; w.dataset.level = adv ? adv.level : "";
  w.dataset.tNs = adv ? String(adv.t_ns) : "";
  $("state").textContent = adv ? `${adv.state} ${adv.reason ? "- " + adv.reason : ""}` : "";
  if (f.person) {
    const st = $("status");
    st.textContent = f.person.stalled ? "NO INPUT: steering neutral" : "driving";
    st.className = f.person.stalled ? "bad" : "";
  }
}

// ---- driving: keys and gamepad to the bridge ----------------------------------------------------------------
const held = { left: false, right: false };
let axis = null, lastPads = {};
function send(m) { if (ws && ws.readyState === 1) { ws.send(JSON.stringify(m)); lc.sent++; } }
function sendState() { send({ type: "state", steer: (held.left ? 1 : 0) - (held.right ? 1 : 0), axis }); }
let lastBeat = null;
function heartbeat() {
  const now = performance.now();
  if (lastBeat !== null) lc.beatGapMs = Math.max(lc.beatGapMs, now - lastBeat);
  lastBeat = now; sendState();
}
function press(what) { lc.pressed = performance.timeOrigin + performance.now(); send({ type: "press", what }); }
const PRESS_KEYS = { ArrowUp: "speed_up", ArrowDown: "speed_down", KeyW: "speed_up", KeyS: "speed_down",
                     KeyQ: "ind_left", KeyE: "ind_right", KeyG: "gap" };
const STEER_KEYS = { ArrowLeft: "left", KeyA: "left", ArrowRight: "right", KeyD: "right" };
function onKey(ev, down) {
  if (lc.mode !== "drive") return;
  if (STEER_KEYS[ev.code]) { held[STEER_KEYS[ev.code]] = down; sendState(); ev.preventDefault(); return; }
  if (!down || ev.repeat) return;
  if (PRESS_KEYS[ev.code]) { press(PRESS_KEYS[ev.code]); ev.preventDefault(); }
  if (ev.code === "Escape") quit();
}
addEventListener("keydown", (e) => onKey(e, true));
addEventListener("keyup", (e) => onKey(e, false));
addEventListener("blur", () => { held.left = held.right = false; sendState(); });   // keys up when focus goes
const PAD_PRESSES = { 4: "ind_left", 5: "ind_right", 12: "speed_up", 13: "speed_down", 0: "gap" };
function pollPad() {
  const pads = navigator.getGamepads ? navigator.getGamepads() : [];
  let a = null;
  for (const p of pads) {
    if (!p) continue;
    a = Math.max(-1, Math.min(1, p.axes[0] || 0));
    for (const [b, what] of Object.entries(PAD_PRESSES)) {
      const on = !!(p.buttons[b] && p.buttons[b].pressed), key = `${p.index}:${b}`;
      if (on && !lastPads[key]) press(what);
      lastPads[key] = on;
    }
    break;
  }
  if (a !== axis) { axis = a; sendState(); }
}
function quit() { press("quit"); overlay("Ending the run..."); }
$("quit").onclick = quit;
function overlay(text) { const o = $("overlay"); o.textContent = text; o.style.display = text ? "flex" : "none"; }

// ---- the recording (bringup/view.py) ----------------------------------------------------------------------
let recording = [], playing = false, playT0 = 0, playK0 = 0;
function seek(k) { k = Math.max(0, Math.min(recording.length - 1, k)); $("slider").value = k; show(recording[k]);
                   $("ptime").textContent = `${recording[k].t.toFixed(2)} s`; }
function play() {
  if (!playing) return;
  const elapsed = (performance.now() - playT0) / 1000, t = recording[playK0].t + elapsed;
  let k = Number($("slider").value);
  while (k + 1 < recording.length && recording[k + 1].t <= t) k++;
  seek(k);
  if (k + 1 >= recording.length) { playing = false; $("play").textContent = "Play"; return; }
  setTimeout(play, 15);
}
$("play").onclick = () => {
  playing = !playing; $("play").textContent = playing ? "Pause" : "Play";
  if (playing) { if (Number($("slider").value) >= recording.length - 1) seek(0);
                 playK0 = Number($("slider").value); playT0 = performance.now(); play(); }
};
$("slider").oninput = () => { playing = false; $("play").textContent = "Play"; seek(Number($("slider").value)); };

// ---- the connection ---------------------------------------------------------------------------------------
function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  // the heartbeat from the moment the socket is open (not from the hello: its round trip left the bridge
  // without a message for over 0.2 s on a slow machine just as the run started); a recording's page stops it
  let beats = null;
  ws.onopen = () => { $("status").textContent = "connected"; heartbeat(); beats = setInterval(heartbeat, 50); };
  ws.onmessage = async (ev) => {
    const m = JSON.parse(ev.data);
    if (m.type === "hello") {
      lc.mode = m.mode; road = m.road || road;
      $("mode").textContent = m.mode === "drive" ? "you drive: the system controls the speed" : `recording: ${m.title || ""}`;
      if (m.mode === "view") {
        clearInterval(beats);
        $("player").style.display = "flex"; $("help").style.display = "none"; $("quitpanel").style.display = "none";
        recording = await (await fetch("/frames.json")).json();
        $("slider").max = String(recording.length - 1); seek(0);
        $("status").textContent = `${recording.length} frames`;
      } else {
        setInterval(pollPad, 20);
      }
    } else if (m.type === "frame") { show(m); }
    else if (m.type === "end") { lc.ended = true; overlay("The run is over: the recording is in the run directory."); }
  };
  ws.onclose = () => { $("status").textContent = "disconnected"; $("status").className = "bad";
                       if (lc.mode === "drive" && !lc.ended) overlay("Disconnected from the bridge."); };
}
let fpsN = 0, fpsT = performance.now();
setInterval(() => { const now = performance.now(); lc.fps = (lc.drawn - fpsN) * 1000 / (now - fpsT);
                    fpsN = lc.drawn; fpsT = now; $("fps").textContent = `${lc.fps.toFixed(0)} fps`; }, 1000);
connect();
drawSoon();
