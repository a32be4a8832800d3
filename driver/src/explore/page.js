// SwingKnee explorer: controls -> GET /api/simulate (the FMU, on the server)
// -> hand-drawn canvas plots and the metrics table. No libraries.
"use strict";

const $ = (id) => document.getElementById(id);

// What the test suite (and a curious user, in the console) can read.
const explore = {
  ready: false,
  inputSeq: 0, // incremented on every control change
  drawnSeq: 0, // the inputSeq whose swing was last drawn
  paintedSeq: 0, // ... and painted (next animation frame)
  draws: 0,
  lastLatencyMs: null, // input event -> plot redrawn (canvas calls done)
  lastPaintLatencyMs: null, // input event -> next animation frame after drawing
  latencies: [],
  lastQuery: null,
  lastResult: null,
  lastError: null,
};
window.explore = explore;

let config = null;
let kind = "mr";
const ranges = {}; // kind -> [[lo, hi] x3]
const values = {}; // kind -> [text x3], as typed or set by a slider

const SCALES = [
  { key: "amplitude", label: "Amplitude A_s", range: [0.5, 1.5] },
  { key: "frequency", label: "Frequency F_s", range: [0.5, 1.5] },
];

// ---- formatting ----------------------------------------------------------

function fmt(v, digits) {
  if (v === null || v === undefined) return "none";
  if (!Number.isFinite(v)) return String(v);
  return v.toFixed(digits);
}

function fmtExp(v) {
  return v === null || v === undefined ? "none" : v.toExponential(3);
}

function num(text) {
  return String(Number(text));
}

function pyFloat(text) {
  const s = num(text);
  return /^-?\d+$/.test(s) ? s + ".0" : s;
}

// ---- controls ------------------------------------------------------------

function damperConfig(k) {
  return config.dampers[k];
}

function stepOf([lo, hi]) {
  return (hi - lo) / 1000;
}

function buildParams() {
  const d = damperConfig(kind);
  const box = $("params");
  box.innerHTML = "";
  d.names.forEach((name, i) => {
    const [lo, hi] = ranges[kind][i];
    const div = document.createElement("div");
    div.className = "param";
    div.innerHTML = `
      <div class="head">
        <label for="p${i}-value"><span class="name">${name}</span> <span class="unit">(${d.units[i]})</span></label>
        <input id="p${i}-value" class="value" type="number" step="any">
      </div>
      <input id="p${i}-range" type="range" aria-label="${name}">
      <div class="range">
        <label>min <input id="p${i}-min" type="number" step="any"></label>
        <label>max <input id="p${i}-max" type="number" step="any"></label>
      </div>`;
    box.appendChild(div);
    const slider = div.querySelector(`#p${i}-range`);
    const value = div.querySelector(`#p${i}-value`);
    const min = div.querySelector(`#p${i}-min`);
    const max = div.querySelector(`#p${i}-max`);
    min.value = lo;
    max.value = hi;
    setSliderRange(i, lo, hi);
    value.value = values[kind][i];
    slider.value = values[kind][i];
    slider.addEventListener("input", () => {
      value.value = slider.value;
      values[kind][i] = slider.value;
      changed();
    });
    value.addEventListener("input", () => {
      values[kind][i] = value.value;
      const v = Number(value.value);
      if (value.value !== "" && Number.isFinite(v)) {
        includeInRange(i, v);
        slider.value = v;
      }
      changed();
    });
    const rangeEdited = () => {
      const a = Number(min.value);
      const b = Number(max.value);
      if (min.value === "" || max.value === "" || !(a < b)) {
        showNote(`${name}: the range needs min < max`);
        return;
      }
      ranges[kind][i] = [a, b];
      setSliderRange(i, a, b);
      slider.value = values[kind][i];
      showNote("");
    };
    min.addEventListener("change", rangeEdited);
    max.addEventListener("change", rangeEdited);
  });
}

function setSliderRange(i, lo, hi) {
  const slider = $(`p${i}-range`);
  slider.min = lo;
  slider.max = hi;
  slider.step = stepOf([lo, hi]);
}

function includeInRange(i, v) {
  const [lo, hi] = ranges[kind][i];
  const [llo, lhi] = damperConfig(kind).limits[i];
  // Beyond the server's limits the value is refused; the slider stays put.
  if ((v >= lo && v <= hi) || v < llo || v > lhi) return;
  const r = [Math.min(lo, v), Math.max(hi, v)];
  ranges[kind][i] = r;
  $(`p${i}-min`).value = r[0];
  $(`p${i}-max`).value = r[1];
  setSliderRange(i, r[0], r[1]);
}

function setValues(list) {
  values[kind] = list.map((v) => String(v));
  list.forEach((v, i) => includeInRange(i, Number(v)));
  buildParams();
}

function buildScales() {
  const box = $("scales");
  box.innerHTML = "";
  const [lo, hi] = config.scale_limits;
  for (const s of SCALES) {
    const div = document.createElement("div");
    div.className = "param";
    div.innerHTML = `
      <div class="head">
        <label for="${s.key}-value"><span class="name">${s.label}</span> <span class="unit">(1 = normal)</span></label>
        <input id="${s.key}-value" class="value" type="number" step="any" min="${lo}" max="${hi}" value="1">
      </div>
      <input id="${s.key}-range" type="range" min="${s.range[0]}" max="${s.range[1]}" step="0.01" value="1" aria-label="${s.label}">`;
    box.appendChild(div);
    const slider = div.querySelector(`#${s.key}-range`);
    const value = div.querySelector(`#${s.key}-value`);
    slider.addEventListener("input", () => {
      value.value = slider.value;
      changed();
    });
    value.addEventListener("input", () => {
      if (value.value !== "") slider.value = value.value;
      changed();
    });
  }
}

function query() {
  const p = new URLSearchParams();
  p.set("damper", kind);
  damperConfig(kind).names.forEach((n, i) => p.set(n, $(`p${i}-value`).value));
  p.set("convention", $("convention").value);
  p.set("source", $("source").value);
  for (const s of SCALES) p.set(s.key, $(`${s.key}-value`).value);
  if (kind === "mr" && $("controller").value === "phase") {
    p.set("controller", "phase");
    config.controller.keys.forEach((k) => p.set(k, $(`gain-${k}`).value));
    p.set("field_c_o", $("gain-field_c_o").value);
  }
  return p.toString();
}

// The phase law's gains and the field's c_o gain: number fields, shown
// with the law on (the MR damper only).
function buildGains() {
  const box = $("gains");
  box.textContent = "";
  const c = config.controller;
  const rows = c.keys.map((k, i) => [k, c.labels[i], c.defaults[i]]);
  rows.push(["field_c_o", "field c_o (N s/m)", c.field_c_o]);
  for (const [key, label, value] of rows) {
    const row = document.createElement("label");
    row.className = "row";
    row.textContent = label + " ";
    const input = document.createElement("input");
    input.type = "number";
    input.id = `gain-${key}`;
    input.value = String(value);
    input.step = "any";
    input.addEventListener("change", changed);
    row.appendChild(input);
    box.appendChild(row);
  }
  showGains();
}

function showGains() {
  const on = kind === "mr";
  $("controller").disabled = !on;
  if (!on) $("controller").value = "off";
  $("gains").hidden = $("controller").value !== "phase";
}

function showNote(text) {
  $("note").textContent = text;
}

// ---- requests: at most one in flight, the latest change wins --------------

let inflight = false;
let pending = null;

function changed() {
  explore.inputSeq += 1;
  pending = { seq: explore.inputSeq, t0: performance.now(), query: query() };
  if (!inflight) send();
}

async function send() {
  const job = pending;
  pending = null;
  inflight = true;
  explore.lastQuery = job.query;
  try {
    const response = await fetch("/api/simulate?" + job.query);
    let body;
    try {
      body = await response.json();
    } catch (e) {
      body = { error: `the server answered ${response.status} without JSON` };
    }
    if (!response.ok) {
      showError(body.error || `the server answered ${response.status}`, job);
    } else {
      draw(body, job);
    }
  } catch (e) {
    showError(`cannot reach the explorer's server (${e.message}); is swingknee explore still running?`, job);
  } finally {
    inflight = false;
    if (pending) send();
  }
}

function showError(message, job) {
  explore.lastError = { seq: job.seq, message };
  const box = $("error");
  box.textContent = "Not simulated: " + message + (explore.lastResult ? " (the plot shows the last valid swing)" : "");
  box.hidden = false;
  document.querySelectorAll(".plot").forEach((p) => p.classList.add("stale"));
  $("status").textContent = "not updated: bad parameters";
  if (!explore.lastResult) drawPlaceholders(message);
}

// ---- drawing -------------------------------------------------------------

function draw(r, job) {
  $("error").hidden = true;
  explore.lastError = null;
  document.querySelectorAll(".plot").forEach((p) => p.classList.remove("stale"));
  const d = damperConfig(r.damper);
  const tEnd = r.time[r.time.length - 1];
  const marks = [
    { x: r.heel_contact_s, color: "#7a7f87", dash: [], label: "heel contact" },
    { x: r.window[1], color: "#b0b4ba", dash: [4, 3], label: "error window end" },
  ];
  plot($("knee-plot"), {
    title: `Knee flexion: ${d.label} damper${r.controller === "phase" ? " under the phase law" : ""}, ${r.convention} convention, ${r.source === "winter" ? "Winter's thigh" : "Eq. (7) thigh"} (A_s ${r.amplitude}, F_s ${r.frequency})`,
    xlabel: "Time from toe-off (s)",
    ylabel: "Knee flexion (deg)",
    xmax: tEnd,
    zero: true,
    marks,
    series: [
      { x: r.time, y: r.normal_deg, color: "#222", width: 1.6, dash: [6, 4], label: "normal gait (Winter)" },
      { x: r.time, y: r.knee_deg, color: "#1565c0", width: 2.2, dash: [], label: `simulated (${d.label})` },
    ],
  });
  plot($("force-plot"), {
    title: "Damper force (tension positive)",
    xlabel: "Time from toe-off (s)",
    ylabel: "Force (N)",
    xmax: tEnd,
    zero: true,
    marks,
    series: [{ x: r.time, y: r.damper_force, color: "#c62828", width: 2, dash: [], label: "damper force" }],
  });
  metricsTable(r);
  explore.lastResult = r;
  if (job.t0 === null) return; // a redraw (window resized), not a new swing
  explore.draws += 1;
  explore.drawnSeq = job.seq;
  const latency = performance.now() - job.t0;
  explore.lastLatencyMs = latency;
  explore.latencies.push(latency);
  $("status").textContent = `FMU swing ${r.simulation_ms.toFixed(2)} ms; input to plot ${latency.toFixed(1)} ms`;
  requestAnimationFrame(() => {
    explore.lastPaintLatencyMs = performance.now() - job.t0;
    explore.paintedSeq = job.seq;
  });
}

function metricsTable(r) {
  const m = r.metrics;
  const n = config.normal_metrics;
  const rows = [
    ["Peak flexion (deg)", "max_flexion_deg", fmt(m.max_flexion_deg, 2), fmt(n.max_flexion_deg, 2)],
    ["Time to full extension (s)", "swing_duration_s", fmt(m.swing_duration_s, 3), fmt(n.swing_duration_s, 3)],
    ["Shank velocity at 0.3 s (rad/s)", "shank_velocity_at_0_3_s_rad_s", fmt(m.shank_velocity_at_0_3_s_rad_s, 3), fmt(n.shank_velocity_at_0_3_s_rad_s, 3)],
    ["RMS error (deg)", "rms_error_deg", fmt(m.rms_error_deg, 3), "-"],
    ["Mean absolute error (deg)", "mean_abs_error_deg", fmt(m.mean_abs_error_deg, 3), "-"],
    ["Objective R, Eq. (6) (rad\u00b2 s)", "objective", fmtExp(m.objective), "-"],
    ["Shank velocity at full extension (rad/s)", "shank_velocity_at_extension_rad_s", fmt(m.shank_velocity_at_extension_rad_s, 2), "-"],
    ["Peak extension-stop force (N)", "peak_stop_force_n", fmt(m.peak_stop_force_n, 1), "-"],
  ];
  const body = $("metrics").querySelector("tbody");
  body.innerHTML = "";
  for (const [label, key, text, normal] of rows) {
    const tr = document.createElement("tr");
    tr.innerHTML = `<td>${label}</td><td id="m-${key}"></td><td>${normal}</td>`;
    const cell = tr.querySelector("td:nth-child(2)");
    cell.textContent = text;
    cell.dataset.value = JSON.stringify(m[key]);
    body.appendChild(tr);
  }
  const a = config.acceptance;
  const rule = `Rule: full extension before heel contact (${r.heel_contact_s.toFixed(3)} s), peak flexion ${a.flexion_band[0]}-${a.flexion_band[1]} deg, impact at most ${a.max_impact_velocity} rad/s.`;
  const v = $("verdict");
  v.className = "verdict " + (r.acceptable ? "ok" : "no");
  v.dataset.acceptable = String(r.acceptable);
  v.innerHTML = "";
  v.append(r.acceptable ? "Acceptable swing" : "Not acceptable");
  const why = document.createElement("span");
  why.className = "why";
  why.textContent = (r.acceptable ? "" : r.reason + ". ") + rule;
  v.appendChild(why);
}

function drawPlaceholders(message) {
  for (const id of ["knee-plot", "force-plot"]) {
    const { ctx, w, h } = setupCanvas($(id));
    ctx.fillStyle = "#7a1616";
    ctx.font = "14px system-ui, 'DejaVu Sans', sans-serif";
    ctx.textAlign = "center";
    ctx.fillText("No swing to show: " + message, w / 2, h / 2);
  }
}

// ---- buttons -------------------------------------------------------------

function widenAll() {
  const d = damperConfig(kind);
  let capped = false;
  ranges[kind] = ranges[kind].map(([lo, hi], i) => {
    const c = 0.5 * (lo + hi);
    const half = hi - lo;
    let a = c - half;
    let b = c + half;
    if (d.non_negative[i]) a = Math.max(a, 0);
    const [llo, lhi] = d.limits[i];
    if (a < llo || b > lhi) capped = true;
    return [Math.max(a, llo), Math.min(b, lhi)];
  });
  showNote(capped ? `ranges capped at the server's limits (Table 1 widened ${config.widen_limit} times)` : "");
  buildParams();
}

function copyText(text, note) {
  const area = $("copied");
  area.value = text;
  area.select();
  showNote(note || "");
  const done = () => {
    if (!note) showNote("copied to the clipboard");
  };
  if (navigator.clipboard && window.isSecureContext) {
    navigator.clipboard.writeText(text).then(done, () => document.execCommand && document.execCommand("copy"));
  } else if (document.execCommand && document.execCommand("copy")) {
    done();
  }
}

function currentValues() {
  return damperConfig(kind).names.map((n, i) => [n, $(`p${i}-value`).value]);
}

function copyCli() {
  const params = currentValues().map(([n, v]) => `${n}=${num(v)}`).join(",");
  const conv = $("convention").value === "literal" ? " --convention literal" : "";
  const text = `swingknee evaluate --damper ${kind} --${kind} ${params}${conv}`;
  const scaled =
    $("source").value !== "winter" || Number($("amplitude-value").value) !== 1 || Number($("frequency-value").value) !== 1;
  copyText(text, scaled ? "note: evaluate always uses Winter's unscaled thigh motion; the thigh settings are not in this command" : "");
}

function copyFmpy() {
  const d = damperConfig(kind);
  const items = [
    ["thigh_source", $("source").value === "winter" ? "2" : "3"],
    ["damper", String(d.fmu_value)],
    ["force_convention", $("convention").value === "literal" ? "2" : "1"],
    ["amplitude_scale", pyFloat($("amplitude-value").value)],
    ["frequency_scale", pyFloat($("frequency-value").value)],
    ...currentValues().map(([n, v]) => [n, pyFloat(v)]),
  ];
  copyText("{" + items.map(([k, v]) => `"${k}": ${v}`).join(", ") + "}");
}

async function loadFit() {
  try {
    const response = await fetch("/api/fits");
    const fits = await response.json();
    const fit = fits[kind];
    if (!fit) {
      showNote(`no ${damperConfig(kind).label} fit in ${fits.path}: run \`swingknee fit\` (or the study) first`);
      return;
    }
    setValues(damperConfig(kind).names.map((n) => fit[n]));
    showNote(`loaded the last ${damperConfig(kind).label} fit from ${fits.path}`);
    changed();
  } catch (e) {
    showNote(`cannot load the last fit: ${e.message}`);
  }
}

// ---- start ---------------------------------------------------------------

async function start() {
  try {
    config = await (await fetch("/api/config")).json();
  } catch (e) {
    $("status").textContent = "cannot load /api/config: " + e.message;
    return;
  }
  for (const k of Object.keys(config.dampers)) {
    ranges[k] = config.dampers[k].table_1_bounds.map((b) => b.slice());
    values[k] = config.dampers[k].table_2.map((v) => String(v));
  }
  $("convention").value = config.convention;
  buildParams();
  buildScales();
  buildGains();
  $("damper").addEventListener("change", () => {
    kind = $("damper").value;
    buildParams();
    showGains();
    changed();
  });
  $("controller").addEventListener("change", () => {
    showGains();
    changed();
  });
  $("convention").addEventListener("change", changed);
  $("source").addEventListener("change", changed);
  $("widen").addEventListener("click", widenAll);
  $("reset-bounds").addEventListener("click", () => {
    ranges[kind] = damperConfig(kind).table_1_bounds.map((b) => b.slice());
    setValues(values[kind]);
    showNote("");
  });
  $("load-table2").addEventListener("click", () => {
    setValues(damperConfig(kind).table_2);
    showNote("loaded the paper's Table 2");
    changed();
  });
  $("load-fit").addEventListener("click", loadFit);
  $("copy-cli").addEventListener("click", copyCli);
  $("copy-fmpy").addEventListener("click", copyFmpy);
  window.addEventListener("resize", () => explore.lastResult && draw(explore.lastResult, { seq: explore.drawnSeq, t0: null }));
  explore.ready = true;
  changed();
}

start();
