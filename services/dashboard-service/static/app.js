// skillmesh dashboard: plain JS, no build step. Reads /api/state once, then follows
// /api/events (server-sent events, each a full row). Views are chosen by the URL hash.
"use strict";

const TEXT = {
  en: {
    fleet: "Fleet", jobs: "Jobs", plans: "Plans", talk: "Conversations", kb: "Knowledge base", bus: "Bus",
    connecting: "connecting…", live: "live", offline: "disconnected",
    robot: "Robot", type: "Type", location: "Location", state: "State", command: "Command", job: "Job",
    progress: "Progress", battery: "Battery", updated: "Last update", call: "Call", robots: "Robots",
    session: "Session", started: "Started", replans: "Re-plans", pause: "Pause", resume: "Resume",
    cancel: "Cancel", nodes: "Nodes", node: "Node", skill: "Skill", outcome: "Outcome", log: "Log",
    explain: "Explain plan", filter: "filter", filter_key: "key contains…", property: "Property",
    value: "Value", origin: "From", changes: "Change log", time: "Time", kind: "Kind", key: "Key",
    payload: "Payload", st_waiting: "pending", st_running: "running", st_finished: "succeeded",
    st_failed: "failed", st_disabled: "skipped", st_paused: "paused",
    s_idle: "idle", s_busy: "busy", s_offline: "offline", s_queued: "queued", s_replanning: "re-planning",
    s_succeeded: "succeeded", s_cancelled: "cancelled", s_exception: "exception", s_running: "running",
    s_failed: "failed", s_paused: "paused",
    fleet_summary: (n, on, busy) => `${n} robots · ${on} online · ${busy} busy`,
    jobs_summary: (q, r, f) => `${q} queued · ${r} running · ${f} finished`,
    no_sessions: "No conversation heard yet.", worker: "worker", system: "system",
    asked: "asked for", confidence: "confidence", planning: "planning…", refused: "refused",
    requirements: "Requirements", candidates: "Candidates", rejected: "Rejected", chosen: "Chosen",
    cost: "cost", explanation: "Explanation", no_control: "This dashboard may not control jobs.",
    inherited: "from concept", own: "on the instance", last: "last:", concept: "concept", instances: "instances",
  },
  de: {
    fleet: "Flotte", jobs: "Aufträge", plans: "Pläne", talk: "Gespräche", kb: "Wissensbasis", bus: "Bus",
    connecting: "verbinde…", live: "live", offline: "getrennt",
    robot: "Roboter", type: "Typ", location: "Ort", state: "Zustand", command: "Befehl", job: "Auftrag",
    progress: "Fortschritt", battery: "Akku", updated: "Zuletzt", call: "Aufruf", robots: "Roboter",
    session: "Sitzung", started: "Begonnen", replans: "Neuplanungen", pause: "Anhalten", resume: "Fortsetzen",
    cancel: "Abbrechen", nodes: "Knoten", node: "Knoten", skill: "Fähigkeit", outcome: "Ergebnis", log: "Protokoll",
    explain: "Plan erklären", filter: "Filter", filter_key: "Schlüssel enthält…", property: "Eigenschaft",
    value: "Wert", origin: "Herkunft", changes: "Änderungen", time: "Zeit", kind: "Art", key: "Schlüssel",
    payload: "Inhalt", st_waiting: "wartend", st_running: "läuft", st_finished: "erledigt",
    st_failed: "fehlgeschlagen", st_disabled: "übersprungen", st_paused: "angehalten",
    s_idle: "frei", s_busy: "beschäftigt", s_offline: "offline", s_queued: "wartend", s_replanning: "wird neu geplant",
    s_succeeded: "erledigt", s_cancelled: "abgebrochen", s_exception: "Ausnahme", s_running: "läuft",
    s_failed: "fehlgeschlagen", s_paused: "angehalten",
    fleet_summary: (n, on, busy) => `${n} Roboter · ${on} online · ${busy} beschäftigt`,
    jobs_summary: (q, r, f) => `${q} wartend · ${r} laufend · ${f} beendet`,
    no_sessions: "Noch kein Gespräch gehört.", worker: "Werker", system: "System",
    asked: "fragt nach", confidence: "Konfidenz", planning: "plane…", refused: "abgelehnt",
    requirements: "Anforderungen", candidates: "Kandidaten", rejected: "Verworfen", chosen: "Gewählt",
    cost: "Kosten", explanation: "Erklärung", no_control: "Dieses Dashboard darf keine Aufträge steuern.",
    inherited: "vom Konzept", own: "an der Instanz", last: "zuletzt:", concept: "Konzept", instances: "Instanzen",
  },
};
const LANG = /^de\b/i.test(navigator.language || "en") ? "de" : "en";
const T = TEXT[LANG];
document.documentElement.lang = LANG;

const dash = window.dash = {
  ready: false, lang: LANG, robots: new Map(), jobs: new Map(), sessions: new Map(),
  kbLog: [], plans: [], allowControl: true, graphs: new Map(), events: 0,
};

function $(sel, root) { return (root || document).querySelector(sel); }
function el(tag, attrs, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null) continue;
    if (k === "class") e.className = v; else if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v); else e.setAttribute(k, v);
  }
  for (const c of kids) if (c !== null && c !== undefined) e.append(c.nodeType ? c : String(c));
  return e;
}
function svg(tag, attrs, ...kids) {
  const e = document.createElementNS("http://www.w3.org/2000/svg", tag);
  for (const [k, v] of Object.entries(attrs || {})) if (v !== undefined && v !== null) e.setAttribute(k, v);
  for (const c of kids) e.append(c.nodeType ? c : document.createTextNode(String(c)));
  return e;
}
function stateWord(s) { return T["s_" + s] || T["st_" + s] || s; }
function chip(s) { return el("span", { class: "state st-" + s, "data-state": s, text: stateWord(s) }); }
function time(ms) { return ms ? new Date(ms).toLocaleTimeString(LANG) : ""; }
function short(id) { return id ? String(id).slice(0, 8) : ""; }

function translate() {
  for (const e of document.querySelectorAll("[data-i18n]")) {
    const v = T[e.dataset.i18n]; if (typeof v === "string") e.textContent = v;
  }
  for (const e of document.querySelectorAll("[data-i18n-ph]")) e.placeholder = T[e.dataset.i18nPh] || e.placeholder;
}

async function api(path, opts) {
  const r = await fetch(path, Object.assign({ headers: { "content-type": "application/json" } }, opts || {}));
  let body = null;
  try { body = await r.json(); } catch (_) { /* empty */ }
  if (!r.ok) throw new Error((body && body.error) || `${r.status} ${r.statusText}`);
  return body;
}

// --- model updates ----------------------------------------------------------------------
function putRobot(r) {
  const old = dash.robots.get(r.id);
  if (!old || r.updated_ms >= old.updated_ms) dash.robots.set(r.id, r);
}
function putJob(j) {
  const old = dash.jobs.get(j.job_id);
  if (!old || j.updated_ms >= old.updated_ms || j.seq > old.seq) dash.jobs.set(j.job_id, j);
}
function putLine(l) {
  if (!dash.sessions.has(l.session)) dash.sessions.set(l.session, []);
  const lines = dash.sessions.get(l.session);
  if (!lines.some(x => x.at_ms === l.at_ms && x.text === l.text && x.who === l.who)) lines.push(l);
}
async function loadState() {
  const s = await api("api/state");
  for (const r of s.robots) putRobot(r);
  for (const j of s.jobs) putJob(j);
  for (const sess of s.sessions) for (const l of sess.lines) putLine(l);
  dash.kbLog = s.kb_log; dash.plans = s.plans; dash.allowControl = s.allow_control;
  dash.ready = true;
  render();
}

let es = null;
function connect() {
  es = new EventSource("api/events");
  es.addEventListener("hello", () => { setLive("live"); loadState().catch(e => console.error(e)); });
  es.addEventListener("robot", e => { putRobot(JSON.parse(e.data)); dash.events++; render(); });
  es.addEventListener("job", e => { putJob(JSON.parse(e.data)); dash.events++; render(); });
  es.addEventListener("line", e => { putLine(JSON.parse(e.data)); dash.events++; render(); });
  es.addEventListener("kb", e => { dash.kbLog.unshift(JSON.parse(e.data)); dash.kbLog.length = Math.min(dash.kbLog.length, 200); render(); });
  es.addEventListener("resync", () => loadState());
  es.onerror = () => setLive("offline");
}
function setLive(s) { const l = $("#live"); l.dataset.live = s; l.textContent = T[s]; }

// --- rendering --------------------------------------------------------------------------
let pending = false;
function render() {
  if (pending) return; pending = true;
  requestAnimationFrame(() => { pending = false; draw(); });
}
function view() {
  const h = location.hash.replace(/^#\/?/, "");
  const [name, arg] = h.split("/");
  return { name: name || "fleet", arg: arg ? decodeURIComponent(arg) : null };
}
function draw() {
  const v = view();
  const shown = v.name === "job" ? "job" : v.name;
  for (const s of document.querySelectorAll(".view")) s.classList.toggle("shown", s.id === "view-" + shown);
  for (const a of document.querySelectorAll("nav a")) a.classList.toggle("active", a.id === "nav-" + (shown === "job" ? "jobs" : shown));
  if (shown === "fleet") drawFleet();
  else if (shown === "jobs") drawJobs();
  else if (shown === "job") drawJob(v.arg);
  else if (shown === "plans") drawPlans();
  else if (shown === "talk") drawTalk();
  else if (shown === "kb") drawKb();
  busView(shown === "bus");
}

function drawFleet() {
  const rows = [...dash.robots.values()].sort((a, b) => a.id.localeCompare(b.id));
  const tb = $("#robots tbody");
  tb.replaceChildren(...rows.map(r => el("tr", { "data-robot": r.id, "data-state": r.state },
    el("td", {}, el("b", { text: r.id })), el("td", { text: r.robot_type }), el("td", { text: r.location }),
    el("td", {}, chip(r.state)),
    el("td", { class: "cmd", text: commandText(r) }),
    el("td", { class: r.command ? "" : "muted" }, r.job ? el("a", { href: "#/job/" + r.job, text: (r.command ? "" : T.last + " ") + short(r.job) + (r.node ? " · " + r.node : "") }) : ""),
    el("td", { text: r.progress != null && r.command ? Math.round(r.progress * 100) + " %" : "" }),
    el("td", { text: r.battery != null ? Math.round(r.battery) + " %" : "—" }),
    el("td", { class: "muted", text: time(r.updated_ms) }))));
  const on = rows.filter(r => r.alive).length, busy = rows.filter(r => r.state === "busy").length;
  $("#fleet-summary").textContent = T.fleet_summary(rows.length, on, busy);
}

function commandText(r) {
  if (!r.command) return "";
  const j = r.job && dash.jobs.get(r.job);
  const n = j && j.nodes.find(x => x.node_id === r.node);
  return (n && n.skill ? n.skill + " " : "") + short(r.command);
}
function jobProgress(j) {
  const robotNodes = j.nodes.filter(n => n.skill || n.robot);
  if (!robotNodes.length) return "";
  const done = robotNodes.filter(n => n.state === "finished").length;
  return `${done}/${robotNodes.length}`;
}
function drawJobs() {
  const rows = [...dash.jobs.values()].sort((a, b) => b.created_ms - a.created_ms);
  $("#jobs tbody").replaceChildren(...rows.map(j => el("tr", { "data-job": j.job_id, "data-state": j.state },
    el("td", {}, el("a", { href: "#/job/" + j.job_id, text: short(j.job_id) })),
    el("td", {}, el("code", { text: j.call })), el("td", {}, chip(j.state)),
    el("td", { text: j.robots.join(", ") }), el("td", { text: jobProgress(j) }),
    el("td", { text: j.session || "" }), el("td", { class: "muted", text: time(j.created_ms) }))));
  const fin = ["succeeded", "failed", "cancelled", "exception"];
  $("#jobs-summary").textContent = T.jobs_summary(rows.filter(j => j.state === "queued").length,
    rows.filter(j => !fin.includes(j.state) && j.state !== "queued").length, rows.filter(j => fin.includes(j.state)).length);
}

let graphFor = null;
function drawJob(id) {
  const j = dash.jobs.get(id);
  $("#job-id").textContent = id || "";
  if (!j) { $("#job-call").textContent = "?"; return; }
  $("#job-call").textContent = j.call;
  $("#job-state").replaceChildren(chip(j.state));
  $("#job-state").dataset.state = j.state;
  $("#job-reason").textContent = j.reason || "";
  $("#job-robots").textContent = j.robots.join(", ") || "—";
  $("#job-replans").textContent = j.replans;
  $("#job-session").replaceChildren(j.session ? el("a", { href: "#/talk", text: j.session }) : "—");
  const final = ["succeeded", "failed", "cancelled", "exception"].includes(j.state);
  $("#btn-pause").disabled = !dash.allowControl || final || j.state === "paused";
  $("#btn-resume").disabled = !dash.allowControl || j.state !== "paused";
  $("#btn-cancel").disabled = !dash.allowControl || final;
  if (!dash.allowControl) $("#control-result").textContent = T.no_control;
  $("#job-nodes tbody").replaceChildren(...j.nodes.map(n => el("tr", { "data-node": n.node_id, "data-state": n.state },
    el("td", {}, el("code", { text: n.node_id })), el("td", {}, chip(n.state)), el("td", { text: n.robot || "" }),
    el("td", { text: n.skill || "" }), el("td", { text: n.outcome || "" }))));
  $("#job-log").replaceChildren(...j.log.map(l => el("li", { "data-kind": l.kind }, el("span", { class: "t", text: time(l.at_ms) }), l.text)));
  if (graphFor !== id) {
    graphFor = id;
    $("#graph").replaceChildren(); $("#graph-problem").textContent = "";
    loadGraph(id, j);
  } else colourGraph(j);
}
async function loadGraph(id, j) {
  try {
    let d = dash.graphs.get(id);
    if (!d) { d = await api("api/jobs/" + encodeURIComponent(id) + "/graph"); dash.graphs.set(id, d); }
    if (graphFor !== id) return;
    drawGraph(d);
    colourGraph(dash.jobs.get(id) || j);
  } catch (e) { $("#graph-problem").textContent = e.message; }
}
function drawGraph(d) {
  const g = $("#graph");
  g.setAttribute("width", d.width); g.setAttribute("height", d.height);
  g.setAttribute("viewBox", `0 0 ${d.width} ${d.height}`);
  g.dataset.task = d.task;
  const pos = new Map(d.nodes.map(n => [n.id, n]));
  const defs = svg("defs", {}, svg("marker", { id: "arrow", viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: "auto-start-reverse" },
    svg("path", { d: "M 0 0 L 10 5 L 0 10 z", fill: "#64748b" })));
  const edges = [];
  for (const e of d.edges) {
    const a = pos.get(e.from), b = pos.get(e.to);
    if (!a || !b) continue;
    const x1 = a.x + a.w / 2, y1 = a.y + a.h, x2 = b.x + b.w / 2;
    let path;
    if (b.y > a.y) { const y2 = b.y; const my = (y1 + y2) / 2; path = `M ${x1} ${y1} C ${x1} ${my}, ${x2} ${my}, ${x2} ${y2}`; }
    else { const xr = Math.max(a.x + a.w, b.x + b.w) + 20; path = `M ${a.x + a.w} ${a.y + a.h / 2} C ${xr} ${a.y}, ${xr} ${b.y + b.h}, ${b.x + b.w} ${b.y + b.h / 2}`; }
    edges.push(svg("path", { d: path, class: e.style, "marker-end": "url(#arrow)" }));
    if (e.label) edges.push(svg("text", { x: (x1 + x2) / 2 + 4, y: (y1 + b.y) / 2, class: "elabel" }, e.label));
  }
  const nodes = d.nodes.map(n => {
    if (n.kind === "join") return svg("g", { class: "node join", "data-node": n.id }, svg("circle", { cx: n.x + n.w / 2, cy: n.y + n.h / 2, r: 6 }));
    return svg("g", { class: "node k-" + n.kind, "data-node": n.id, "data-state": "waiting" },
      svg("title", {}, `${n.id} (${n.kind})${n.label ? "\n" + n.label : ""}`),
      svg("rect", { x: n.x, y: n.y, width: n.w, height: n.h }),
      svg("text", { x: n.x + 8, y: n.y + 17 }, clip(n.id, 26)),
      svg("text", { x: n.x + 8, y: n.y + 33, class: "sub" }, clip(n.label || n.kind, 30)));
  });
  $("#graph").replaceChildren(defs, ...edges, ...nodes);
}
function clip(s, n) { s = String(s); return s.length > n ? s.slice(0, n - 1) + "…" : s; }
function colourGraph(j) {
  const st = new Map(j.nodes.map(n => [n.node_id, n.state]));
  let running = null;
  for (const g of document.querySelectorAll("#graph g.node[data-state]")) {
    const s = st.get(g.dataset.node) || "waiting";
    if (g.dataset.state !== s) { g.dataset.state = s; if (s === "running") running = g; }
  }
  // Keep the node that just started in view.
  if (running) {
    const box = $("#graph-box"), r = running.querySelector("rect");
    const y = +r.getAttribute("y"), x = +r.getAttribute("x");
    if (y < box.scrollTop || y + 44 > box.scrollTop + box.clientHeight) box.scrollTop = Math.max(0, y - box.clientHeight / 3);
    if (x < box.scrollLeft || x + 180 > box.scrollLeft + box.clientWidth) box.scrollLeft = Math.max(0, x - box.clientWidth / 3);
  }
}
async function control(action) {
  const id = view().arg;
  $("#control-result").textContent = "…";
  try {
    const j = await api("api/jobs/" + encodeURIComponent(id) + "/control", { method: "POST", body: JSON.stringify({ action }) });
    putJob(j); $("#control-result").textContent = "✓ " + action; render();
  } catch (e) { $("#control-result").textContent = e.message; }
}

function drawPlans() {
  $("#plans").replaceChildren(...dash.plans.map(p => {
    const box = el("div", { class: "plan" }, el("h3", {}, el("code", { text: p.call }), " ", el("span", { class: "muted", text: time(p.at_ms) })));
    const r = p.reply;
    if (r.outcome === "refused" || r.refusal) {
      const f = r.refusal;
      box.append(el("p", {}, el("b", { text: T.refused + ": " }), (f.messages && f.messages[LANG]) || f.message, el("span", { class: "muted", text: ` (${f.stage}, ${f.cause})` })));
      return box;
    }
    const plan = r.plan;
    box.append(el("p", {}, el("b", { text: T.chosen + ": " }), plan.chosen.robots.join(" + "), ` · ${T.cost} ${plan.chosen.cost.total.toFixed(2)}`,
      el("span", { class: "muted", text: ` · ${plan.combinations_considered} · ${plan.planning_ms.toFixed(0)} ms` })));
    const costs = el("table", {}, el("tr", {}, el("th", { text: T.robot }), el("th", { text: "value" }), el("th", { text: "runtime s" }), el("th", { text: "queued s" }), el("th", { text: T.cost })),
      ...plan.chosen.cost.robots.map(c => el("tr", {}, el("td", { text: c.robot }), el("td", { text: c.value.toFixed(2) }), el("td", { text: c.runtime_s.toFixed(1) }), el("td", { text: c.queued_s.toFixed(1) }), el("td", { text: c.cost.toFixed(2) }))));
    box.append(costs);
    if (plan.requirements.length) box.append(el("h3", { text: T.requirements }), el("ul", {}, ...plan.requirements.map(q => el("li", {}, el("b", { text: q.label + ": " }), q.robot_requirements.join(" | ")))));
    if (plan.candidates.length) box.append(el("h3", { text: T.candidates }), el("ul", {}, ...plan.candidates.map(c => el("li", {}, el("b", { text: c.combination + ": " }), c.collections.map(x => "{" + x.join(", ") + "}").join(" ")))));
    if (plan.rejected.length) box.append(el("h3", { text: T.rejected }), el("ul", { class: "rejected" }, ...plan.rejected.map(x => el("li", {}, "{" + x.candidate.join(", ") + "} ", el("span", { class: "muted", text: `${x.combination}, ${x.stage}: ` }), x.reason))));
    if (plan.explanation.length) box.append(el("h3", { text: T.explanation }), el("pre", { text: plan.explanation.join("\n") }));
    return box;
  }));
}
async function explain(ev) {
  ev.preventDefault();
  const call = $("#plan-call").value.trim(); if (!call) return;
  $("#plan-status").textContent = T.planning;
  try { const p = await api("api/plans", { method: "POST", body: JSON.stringify({ call }) }); dash.plans.unshift(p); $("#plan-status").textContent = ""; render(); }
  catch (e) { $("#plan-status").textContent = e.message; }
}

function drawTalk() {
  const ss = [...dash.sessions.entries()].sort((a, b) => (b[1].at(-1) || {}).at_ms - (a[1].at(-1) || {}).at_ms);
  if (!ss.length) { $("#sessions").replaceChildren(el("p", { class: "muted", text: T.no_sessions })); return; }
  $("#sessions").replaceChildren(...ss.map(([id, lines]) => el("div", { class: "session", "data-session": id },
    el("h3", { text: id }),
    ...lines.map(l => el("div", { class: "line", "data-who": l.who },
      el("span", { class: "t muted", text: time(l.at_ms) + " " }), el("span", { class: "who", text: T[l.who] + ": " }),
      el("span", { class: "text", text: l.text }),
      el("span", { class: "meta", text: [l.kind, l.asked ? T.asked + " " + l.asked : null, l.confidence != null ? T.confidence + " " + l.confidence.toFixed(2) : null, l.job_id ? short(l.job_id) : null].filter(Boolean).join(" · ") }))))));
}

let kbIndex = null, kbShown = null;
async function drawKb() {
  if (!kbIndex) {
    try { kbIndex = await api("api/kb"); } catch (e) { $("#kb-title").textContent = e.message; return; }
  }
  const f = $("#kb-filter").value.toLowerCase();
  const items = kbIndex.instances.filter(i => !f || i.id.toLowerCase().includes(f) || i.concepts.join(" ").toLowerCase().includes(f));
  const concepts = kbIndex.concepts.filter(c => !f || c.toLowerCase().includes(f));
  $("#kb-list").replaceChildren(
    ...items.slice(0, 500).map(i => el("li", { "data-id": i.id, onclick: () => showInstance(i.id) }, i.id, el("span", { class: "c", text: i.concepts.join(", ") }))),
    ...concepts.slice(0, 300).map(c => el("li", { "data-concept": c, onclick: () => showConcept(c) }, el("i", { text: c }), el("span", { class: "c", text: T.concept }))));
  $("#kb-log").replaceChildren(...dash.kbLog.map(e => el("li", {}, el("span", { class: "t", text: time(e.at_ms) + " r" + e.revision }), e.changes.map(describeChange).join("; "))));
}
function describeChange(c) {
  if (c.op === "set_property") return `${c.id}.${c.property} = ${JSON.stringify(c.value)}`;
  if (c.op === "remove_property") return `${c.id}.${c.property} ⌫`;
  if (c.op === "add_instance") return `+ ${c.instance.id}`;
  if (c.op === "remove_instance") return `− ${c.id}`;
  return JSON.stringify(c);
}
async function showInstance(id) {
  kbShown = id;
  try {
    const v = await api("api/kb/instance/" + encodeURIComponent(id));
    if (kbShown !== id) return;
    $("#kb-title").textContent = `${v.id} (${(v.concepts || []).join(", ")})`;
    $("#kb-props tbody").replaceChildren(...(v.properties || []).map(p => el("tr", {},
      el("td", { text: (p.declared_by ? p.declared_by + "." : "") + p.name }), el("td", {}, el("code", { text: JSON.stringify(p.value) })),
      el("td", { class: "muted", text: originText(p.value_from) }))));
  } catch (e) { $("#kb-title").textContent = e.message; }
}
async function showConcept(name) {
  kbShown = name;
  try {
    const v = await api("api/kb/concept/" + encodeURIComponent(name));
    if (kbShown !== name) return;
    $("#kb-title").textContent = `${v.name} ⊂ ${(v.parents || []).join(", ") || "—"} · ${v.instances.length} ${T.instances}`;
    $("#kb-props tbody").replaceChildren(...(v.properties || []).map(p => el("tr", {},
      el("td", { text: (p.declared_by ? p.declared_by + "." : "") + p.name }), el("td", {}, el("code", { text: JSON.stringify(p.value) })),
      el("td", { class: "muted", text: originText(p.value_from) }))));
  } catch (e) { $("#kb-title").textContent = e.message; }
}
function originText(o) {
  if (!o) return "";
  return o.kind === "instance" ? T.own : `${T.inherited} ${o.name}`;
}

let busEs = null;
function busView(on) {
  if (on && !busEs) {
    const f = $("#bus-filter").value;
    api("api/bus?limit=200&filter=" + encodeURIComponent(f)).then(list => { $("#bus tbody").replaceChildren(); list.forEach(addBus); });
    busEs = new EventSource("api/bus/stream?filter=" + encodeURIComponent(f));
    busEs.addEventListener("bus", e => { if (!$("#bus-pause").checked) addBus(JSON.parse(e.data)); });
  } else if (!on && busEs) { busEs.close(); busEs = null; }
}
function addBus(e) {
  const tb = $("#bus tbody");
  tb.prepend(el("tr", { "data-kind": e.kind }, el("td", { class: "muted", text: time(e.at_ms) }), el("td", { text: e.kind }),
    el("td", {}, el("code", { text: e.key })), el("td", { class: "p", text: e.payload == null ? "" : clip(JSON.stringify(e.payload), 400) })));
  while (tb.children.length > 300) tb.lastChild.remove();
}

translate();
for (const b of document.querySelectorAll(".controls button")) b.addEventListener("click", () => control(b.dataset.action));
$("#plan-form").addEventListener("submit", explain);
$("#kb-filter").addEventListener("input", render);
$("#bus-filter").addEventListener("change", () => { busView(false); render(); });
window.addEventListener("hashchange", render);
connect();
render();
