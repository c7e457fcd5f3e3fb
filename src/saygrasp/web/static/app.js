// The page: one websocket for the session's events (it reconnects and is sent the current state),
// fetch() for what the user does (say, upload a recording, stop). Every request carries the token
// from the page's URL (the X-Saygrasp-Token header or ?token=).
import { Recorder, MAX_SECONDS } from "/static/recorder.js";

const token = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
const STAGES = ["speech", "language", "perception", "grasp", "motion", "execution"];
let cloud = null;
let busy = false;

async function startCloud() {
  try {
    const { CloudView } = await import("/static/viewer.js");
    cloud = new CloudView($("cloud"));
  } catch (err) { // no WebGL (or the module failed): the rest of the page works without it
    $("cloud").textContent = `3D view unavailable: ${err.message || err}`;
  }
}

function notice(text, info = false) {
  $("notice").textContent = text || "";
  $("notice").className = info ? "info" : "";
}

function setBusy(value) {
  busy = value;
  const pill = $("connection");
  if (pill.classList.contains("down")) return;
  pill.textContent = value ? "robot busy" : "ready";
  pill.className = "pill " + (value ? "busy" : "ok");
}

const ALIASES = { place: "motion" }; // a put-down plans its place pose with the motion

function showStage(stage, finished = false) {
  const at = finished ? STAGES.length : STAGES.indexOf(ALIASES[stage] || stage);
  document.querySelectorAll("#stages li").forEach((li, i) => {
    li.className = at < 0 ? "" : i < at ? "done" : i === at ? "active" : "";
  });
}

function showView(msg) {
  if (!msg) return;
  $("rgb").src = msg.rgb;
  $("depth").src = msg.depth;
  $("simtime").textContent = msg.sim_time !== undefined ? `t = ${msg.sim_time.toFixed(1)} s` : "";
}

function showPerception(msg) {
  const mask = $("mask");
  if (msg && msg.mask) { mask.src = msg.mask; mask.hidden = false; } else { mask.hidden = true; }
  if (cloud) cloud.show(msg);
}

// The parse as one line: action · target · relation · selector · destination · status.
function commandText(c) {
  if (!c) return "–";
  const words = (part) => (part && (part.words || part.kind || part.head)) || JSON.stringify(part);
  const parts = [c.action];
  if (c.target) {
    const names = (c.target.object_names || []).join("/");
    parts.push(`target: ${words(c.target)}${names && names !== c.target.head ? ` (${names})` : ""}`);
  }
  if (c.relation) parts.push(`relation: ${words(c.relation)}`);
  if (c.selector) parts.push(`selector: ${words(c.selector)}`);
  if (c.destination) parts.push(`to: ${words(c.destination)}`);
  parts.push(c.status + (c.message ? `: ${c.message}` : ""));
  return parts.filter(Boolean).join(" · ");
}

function describe(result) {
  if (!result) return "";
  if (result.status === "asked") return result.question || "";
  return result.reason || (result.holding ? `holding the ${result.holding.replace(/_/g, " ")}` : "");
}

function historyItem(result) {
  const li = document.createElement("li");
  li.value = result.turn || 0;
  const status = document.createElement("span");
  status.className = `status ${result.status}`;
  status.textContent = result.status;
  const heard = result.heard ? ` “${result.heard}”` : "";
  li.append(status, document.createTextNode(`${heard} — ${describe(result)}`));
  return li;
}

function showQuestion(result) {
  const box = $("question");
  const answers = (result && result.answers) || [];
  if (!result || result.status !== "asked") { box.hidden = true; return; }
  $("question-text").textContent = result.question || "which one?";
  const holder = $("answers");
  holder.replaceChildren(...answers.map((a) => {
    const b = document.createElement("button");
    b.textContent = a.label;
    b.addEventListener("click", () => say(a.say));
    return b;
  }));
  box.hidden = false;
}

function showResult(result, remember = true) {
  if (!result) return;
  $("heard").textContent = result.heard || "–";
  $("command").textContent = commandText(result.command);
  $("outcome").innerHTML = "";
  const status = document.createElement("span");
  status.className = `status ${result.status}`;
  status.textContent = result.status;
  $("outcome").append(status, document.createTextNode(` ${describe(result)}`));
  if (remember) $("history").prepend(historyItem(result));
  showQuestion(result);
  if (result.status === "success") showStage(null, true);
}

const handlers = {
  state(msg) {
    $("history").replaceChildren();
    (msg.history || []).forEach((r) => $("history").prepend(historyItem(r)));
    const last = (msg.history || []).at(-1);
    if (last) showResult(last, false);
    showView(msg.view);
    showPerception(msg.perception);
    setBusy(msg.busy);
    if (msg.turn) { showStage(msg.turn.stage); $("heard").textContent = msg.turn.heard || "…"; }
  },
  turn_start(msg) {
    setBusy(true); showStage(null); showQuestion(null); notice("");
    // a typed turn is heard as typed; a recording's transcript comes with "heard"
    $("heard").textContent = msg.utterance || "…"; $("command").textContent = "–"; $("outcome").textContent = "…";
  },
  stage(msg) { showStage(msg.stage); },
  heard(msg) { $("heard").textContent = msg.text || "(nothing heard)"; },
  command(msg) { $("command").textContent = commandText(msg.command); },
  perception(msg) { showPerception(msg); },
  view(msg) { showView(msg); },
  say(msg) { notice(`robot: ${msg.text}`, true); },  // before it moves an object the command did not name
  stopping() { notice("stopping the arm…", true); },
  done(msg) { setBusy(false); showResult(msg.result); },
  refused(msg) { notice(msg.message); },
};

function connect(delay = 500) {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  const ws = new WebSocket(`${scheme}://${location.host}/ws?token=${encodeURIComponent(token)}`);
  ws.onopen = () => { $("connection").className = "pill ok"; $("connection").textContent = "ready"; delay = 500; };
  ws.onmessage = (e) => { const msg = JSON.parse(e.data); (handlers[msg.type] || (() => {}))(msg); };
  ws.onclose = () => { // the server keeps the state; come back and be sent it
    $("connection").className = "pill down";
    $("connection").textContent = "disconnected: reconnecting…";
    setTimeout(() => connect(Math.min(delay * 2, 5000)), delay);
  };
}

async function post(path, body, type) {
  const response = await fetch(`${path}?token=${encodeURIComponent(token)}`, {
    method: "POST", headers: { "X-Saygrasp-Token": token, "Content-Type": type }, body });
  let answer = {};
  try { answer = await response.json(); } catch (err) { answer = { message: response.statusText }; }
  if (!response.ok) notice(answer.message || `refused (${response.status})`);
  return answer;
}

async function say(text) {
  text = (text || "").trim();
  if (!text) return;
  notice("");
  const answer = await post("/api/say", JSON.stringify({ text }), "application/json");
  if (answer.accepted) $("text").value = "";
}

// -- push to talk ------------------------------------------------------------------------
const recorder = new Recorder();
let recording = false, limitTimer = null;

function micRefused(err) {
  const why = err && err.name === "NotAllowedError" ? "The browser denied the microphone"
    : err && err.name === "NotFoundError" ? "No microphone was found"
    : `The microphone is not available (${(err && err.message) || err})`;
  notice(`${why}: type the command in the box instead.`);
  $("talk").disabled = true;
  $("talk").title = why;
  $("text").focus();
}

async function talkStart(e) {
  e.preventDefault();
  if (recording || $("talk").disabled) return;
  if (busy) { notice("the robot is busy; wait until it is done, or press stop"); return; }
  recording = true;
  $("talk").classList.add("recording");
  $("talk").textContent = "recording: let go to send";
  try {
    await recorder.start();
    post("/api/listening", "", "application/json"); // look at the table while the words are said
    limitTimer = setTimeout(talkEnd, MAX_SECONDS * 1000);
    if (!recording) await talkEnd(); // let go while the microphone was opening
  } catch (err) {
    recording = false; resetTalk(); micRefused(err);
  }
}

function resetTalk() {
  $("talk").classList.remove("recording");
  $("talk").textContent = "hold to talk";
}

async function talkEnd() {
  if (!recorder.stream) { recording = false; return; }
  clearTimeout(limitTimer);
  recording = false;
  resetTalk();
  const seconds = recorder.seconds();
  const wav = await recorder.stop();
  if (seconds < 0.3) { notice("hold the button while you speak"); return; }
  notice("sending the recording…", true);
  const answer = await post("/api/audio", wav, "audio/wav");
  if (answer.accepted) notice("");
}

function wire() {
  const talk = $("talk");
  talk.addEventListener("pointerdown", talkStart);
  for (const ev of ["pointerup", "pointerleave", "pointercancel"]) talk.addEventListener(ev, () => { if (recording) talkEnd(); });
  $("typed").addEventListener("submit", (e) => { e.preventDefault(); say($("text").value); });
  $("stop").addEventListener("click", () => post("/api/stop", "{}", "application/json"));
  document.addEventListener("keydown", (e) => { if (e.key === "Escape") post("/api/stop", "{}", "application/json"); });
}

wire();
connect();
startCloud();
