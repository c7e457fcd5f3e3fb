"""Session benchmark (issue 18, section 3): cold start, warm typed and spoken turns, memory over 200 turns.

    python benchmarks/bench_session.py                  # everything, about 5 minutes on 2 shared cores
    python benchmarks/bench_session.py --turns 50 --runs 1 --skip-cold   # a quicker look
    python benchmarks/bench_session.py --warm 30 --runs 5 --turns 500    # more repetitions

What is timed ("grasp chosen" = everything before the arm moves: the command read, the camera frame
rendered, perception, grasp selection and a collision-free motion plan; the next thing would be the
"execution" stage):
1. Cold: a subprocess ``python -m saygrasp session --scene S --json`` given the first command on stdin;
   seconds from spawning it to its "session ready" line, and to grasp chosen (the first turn's JSON line
   arrives, less that turn's execution time). Beside it ``saygrasp run --say`` on the same command
   (wall time of the process, which also executes the pick and writes its report), as a ratio.
2. Warm typed: one in-process ``Session`` with ``PipelineConfig(execute=False)`` (the pipeline stops
   "planned" once the plan exists, so nothing moves and every turn sees the same table); from calling
   ``Session.turn(text)`` to its return, which is when execution would start. No ``on_event`` (as the
   terminal front end); the browser's path (``on_event`` set: a view rendered at the start of the turn,
   the point cloud sent) is timed too, for information.
3. Warm spoken: the same commands synthesised with espeak-ng (en-us, 160 wpm) plus the bundled
   demo_command.wav; ``Session.turn(path)`` from call to return (the recording is complete when the turn
   starts, so this is speech end -> grasp chosen; it includes reading the WAV). Beside it
   ``saygrasp run --audio`` on the same recordings.
4. Memory: a fresh process runs ``--turns`` typed turns in one session (execute=False), cycling through
   the commands plus one asked back ("pick up the red apple"), its "cancel", and one refused ("pick up
   the teapot"); resident memory (psutil RSS) after turn 1 and after the last, growth in %.

The ratios are ``saygrasp run`` wall time / the session's time: how many times sooner a command is
ready in a live session than as a new process. Targets: cold <= 20 s, typed <= 0.5 s mean, spoken
<= 1.0 s mean, memory growth <= 10 %. Timings on shared CPUs vary with load: the load average is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from saygrasp.eval.machine import cpu_description

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

ROOT = Path(__file__).resolve().parents[1]
ASSETS = ROOT / "src" / "saygrasp" / "assets"
DEMO_SCENE = ASSETS / "demo_scene.yaml"
DEMO_WAV = ASSETS / "demo_command.wav"
# Each names one object of the demo scene, so none is asked back.
COMMANDS = ("pick up the red apple left of the mug", "pick up the banana", "pick up the blue can",
            "pick up the green apple", "pick up the yellow block")
# Mixed into the memory run: the dialogue's other paths (a question, its cancel, a refusal).
DIALOGUE = ("pick up the red apple", "cancel", "pick up the teapot")
GRASP_STAGES = ("language", "perception", "grasp", "motion")
TARGETS = {"cold": 20.0, "typed": 0.5, "spoken": 1.0, "memory": 10.0}


@dataclass
class Row:
    """One line of the result table."""

    name: str
    value: float
    unit: str  # "s" or "%"
    target: float | None = None  # at most this; None = for information
    note: str = ""

    @property
    def verdict(self) -> str:
        if self.target is None:
            return "info"
        return "pass" if self.value <= self.target else "FAIL"


def format_table(rows: list[Row]) -> str:
    """The result rows as a Markdown table: measure, value, target, verdict, note."""
    lines = ["| measure | value | target | verdict | note |", "|---|---:|---:|---|---|"]
    for r in rows:
        value = f"{r.value:.3f} {r.unit}" if r.unit == "s" else f"{r.value:.1f} {r.unit}"
        target = "" if r.target is None else f"<= {r.target:g} {r.unit}"
        lines.append(f"| {r.name} | {value} | {target} | {r.verdict} | {r.note} |")
    return "\n".join(lines)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=DEMO_SCENE, help="scene YAML (default: the demo scene)")
    ap.add_argument("--warm", type=int, default=10, help="warm typed turns (and the spoken ones cycle "
                    "through the same commands once each)")
    ap.add_argument("--runs", type=int, default=2, help="one-shot `saygrasp run` processes per kind "
                    "(typed, spoken), on the first commands")
    ap.add_argument("--turns", type=int, default=200, help="turns in the memory run")
    ap.add_argument("--skip-cold", action="store_true", help="leave out the cold-start subprocesses")
    ap.add_argument("--memory-child", action="store_true", help=argparse.SUPPRESS)  # the memory run's process
    args = ap.parse_args(argv)
    for name in ("warm", "runs", "turns"):
        if getattr(args, name) < 1:
            ap.error(f"--{name} must be at least 1")
    return args


# -- subprocesses ---------------------------------------------------------------------------------


def _saygrasp(*args: str) -> list[str]:
    return [sys.executable, "-m", "saygrasp", *args]


def _child_env() -> dict[str, str]:
    """The environment for the subprocesses: they import the same saygrasp as this process."""
    import saygrasp

    src = str(Path(saygrasp.__file__).resolve().parents[1])
    return {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in (src, os.environ.get("PYTHONPATH")) if p)}


def cold_session(scene: Path, line: str) -> dict:
    """Spawn ``saygrasp session --json``, give it one line; when it was ready and when the grasp was chosen."""
    start, cpu0 = time.perf_counter(), _children_cpu()
    proc = subprocess.Popen(_saygrasp("session", "--scene", str(scene), "--json"), stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT, env=_child_env())
    ready: list[float] = []

    def watch_stderr() -> None:
        assert proc.stderr is not None
        for raw in proc.stderr:
            if not ready and raw.startswith(b"session ready"):
                ready.append(time.perf_counter() - start)

    watcher = threading.Thread(target=watch_stderr, daemon=True)
    watcher.start()
    assert proc.stdin is not None and proc.stdout is not None
    proc.stdin.write(line.encode() + b"\n")
    proc.stdin.close()  # end of input: the session ends after this turn
    first = proc.stdout.readline()
    arrived = time.perf_counter() - start
    proc.stdout.read()
    code = proc.wait(timeout=300)
    watcher.join(timeout=10)
    if not first:
        raise RuntimeError(f"saygrasp session printed no turn (exit {code})")
    turn = json.loads(first)
    timings = turn["timings"]
    return {"ready": ready[0] if ready else float("nan"), "turn": timings["turn"],
            "grasp_chosen": arrived - timings.get("execution", 0.0), "status": turn["status"],
            "exit": code, "total": time.perf_counter() - start, "cpu": _children_cpu() - cpu0}


def _children_cpu() -> float:
    """CPU seconds of this process's finished children, user and system."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def one_shot(scene: Path, out: Path, *, say: str | None = None, audio: Path | None = None) -> float:
    """Wall seconds of one ``saygrasp run`` process (it loads everything, runs, executes, reports)."""
    given = ["--say", say] if say is not None else ["--audio", str(audio)]
    start, cpu0 = time.perf_counter(), _children_cpu()
    done = subprocess.run(_saygrasp("run", "--scene", str(scene), *given, "--out", str(out)), cwd=ROOT, check=False, env=_child_env(),
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"saygrasp run {given} failed ({done.returncode}): {done.stderr[-500:]!r}")
    _say(f"  saygrasp run {' '.join(given)}: {wall:.1f} s wall, {_children_cpu() - cpu0:.1f} s CPU")
    return wall


# -- in-process sessions --------------------------------------------------------------------------


def _session(scene: Path, speech: bool):
    from saygrasp.app.config import PipelineConfig
    from saygrasp.app.session import Session

    session = Session(scene, config=PipelineConfig(execute=False))
    setup = session.preload(speech=speech)
    return session, setup


def timed_turns(session, utterances: list, on_event=None) -> list[dict]:
    """Each utterance as one turn: wall seconds from the call to its return, CPU seconds (all the
    process's threads: Whisper decodes on 2), status, stage timings."""
    out = []
    for u in utterances:
        t0, c0 = time.perf_counter(), time.process_time()
        result = session.turn(u, on_event=on_event)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        out.append({"utterance": str(u), "wall": wall, "cpu": cpu, "status": result.status, "heard": result.heard,
                    "target": (result.target or {}).get("object"), "timings": dict(result.timings)})
    return out


def stage_means(turns: list[dict], stages: tuple[str, ...]) -> dict[str, float]:
    return {s: statistics.fmean(t["timings"].get(s, 0.0) for t in turns) for s in stages}


def make_recordings(folder: Path) -> list[tuple[Path, float]]:
    """The commands spoken by espeak-ng, plus the bundled demo recording, with their durations (s)."""
    import soundfile as sf

    from saygrasp.speech.tts import speak

    paths = [speak(text, folder / f"cmd{i}.wav") for i, text in enumerate(COMMANDS)] + [DEMO_WAV]
    return [(p, sf.info(str(p)).duration) for p in paths]


def memory_run(scene: Path, turns: int) -> dict:
    """``turns`` typed turns in one session; RSS (MiB) after turn 1, every 50 turns, and at the end."""
    import psutil

    session, _ = _session(scene, speech=False)
    cycle = list(COMMANDS) + list(DIALOGUE)
    process = psutil.Process()
    rss: dict[int, float] = {}
    statuses: dict[str, int] = {}
    try:
        for i in range(1, turns + 1):
            status = session.turn(cycle[(i - 1) % len(cycle)]).status
            statuses[status] = statuses.get(status, 0) + 1
            if i in (1, len(cycle), turns) or i % 50 == 0:
                rss[i] = process.memory_info().rss / 2**20
                print(f"  memory: turn {i:4d}  RSS {rss[i]:7.1f} MiB", file=sys.stderr, flush=True)
    finally:
        session.close()
    return {"rss": rss, "statuses": statuses, "cycle": len(cycle)}


# -- the report -------------------------------------------------------------------------------------




def _commit() -> str:
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                          check=False)
    return done.stdout.strip() or "unknown"


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _ratio(run_s: list[float], session_s: float) -> str:
    return f"saygrasp run {statistics.fmean(run_s):.1f} s mean of {len(run_s)} = {statistics.fmean(run_s) / session_s:.1f}x"


def _mean(turns: list[dict], key: str) -> float:
    return statistics.fmean(t[key] for t in turns)


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load {one:.1f}/{five:.1f} (1/5 min)"


def _stages(means: dict[str, float]) -> str:
    return ", ".join(f"{k} {1000 * v:.0f}" for k, v in means.items()) + " ms"


def bench_cold(args, tmp: Path) -> list[Row]:
    _say("cold start: saygrasp session (subprocess) ...")
    cold = cold_session(args.scene, COMMANDS[0])
    _say(f"  {cold}")
    run_s = [one_shot(args.scene, tmp / "cold_run", say=COMMANDS[0])]
    return [Row("cold: start -> session ready", cold["ready"], "s"),
            Row("cold: start -> first grasp chosen", cold["grasp_chosen"], "s", TARGETS["cold"],
                f"'{COMMANDS[0]}' {cold['status']}; session process {cold['cpu']:.1f} s CPU to its exit; "
                f"{_ratio(run_s, cold['grasp_chosen'])}; {_load()}")]


def bench_typed(args, session, tmp: Path) -> list[Row]:
    texts = [COMMANDS[i % len(COMMANDS)] for i in range(args.warm)]
    _say(f"warm typed: {len(texts)} turns ...")
    turns = timed_turns(session, texts)
    for t in turns:
        _say(f"  {t['wall']:.3f} s  {t['status']:8s} {t['target']}  {t['utterance']}")
    walls = [t["wall"] for t in turns]
    ok = sum(t["status"] == "success" for t in turns)
    means = stage_means(turns, GRASP_STAGES)
    events: list[str] = []
    browser = timed_turns(session, texts, on_event=lambda kind, data: events.append(kind))
    run_s = [one_shot(args.scene, tmp / f"typed_run{i}", say=COMMANDS[i % len(COMMANDS)]) for i in range(args.runs)]
    mean = statistics.fmean(walls)
    return [Row("warm typed: command -> grasp chosen, mean", mean, "s", TARGETS["typed"],
                f"{ok}/{len(turns)} planned; CPU {_mean(turns, 'cpu'):.3f} s/turn; stages {_stages(means)}; "
                f"{_ratio(run_s, mean)}; {_load()}"),
            Row("warm typed: max", max(walls), "s"),
            Row("warm typed, browser path (on_event), mean", statistics.fmean(t["wall"] for t in browser), "s",
                note=f"{len(events)} events")]


def bench_spoken(args, session, tmp: Path) -> list[Row]:
    recordings = make_recordings(tmp)
    _say(f"warm spoken: {len(recordings)} recordings ...")
    turns = timed_turns(session, [p for p, _ in recordings])
    for t, (_, dur) in zip(turns, recordings):
        _say(f"  {t['wall']:.3f} s  {t['status']:8s} {t['target']}  ({dur:.1f} s audio) heard '{t['heard']}'")
    walls = [t["wall"] for t in turns]
    ok = sum(t["status"] == "success" for t in turns)
    durations = [d for _, d in recordings]
    means = stage_means(turns, ("speech", *GRASP_STAGES))
    run_s = [one_shot(args.scene, tmp / f"spoken_run{i}", audio=recordings[i % len(recordings)][0])
             for i in range(args.runs)]
    mean = statistics.fmean(walls)
    return [Row("warm spoken: speech end -> grasp chosen, mean", mean, "s", TARGETS["spoken"],
                f"{ok}/{len(turns)} planned; audio {min(durations):.1f}-{max(durations):.1f} s; "
                f"CPU {_mean(turns, 'cpu'):.3f} s/turn; stages {_stages(means)}; {_ratio(run_s, mean)}; {_load()}"),
            Row("warm spoken: max", max(walls), "s")]


def bench_memory(args) -> list[Row]:
    _say(f"memory: {args.turns} turns in a fresh process ...")
    done = subprocess.run([sys.executable, __file__, "--memory-child", "--scene", str(args.scene),
                           "--turns", str(args.turns)], cwd=ROOT, stdout=subprocess.PIPE, text=True, check=True,
                          env=_child_env())
    mem = json.loads(done.stdout.strip().splitlines()[-1])
    rss = {int(k): v for k, v in mem["rss"].items()}
    first, last = rss[1], rss[max(rss)]
    steps = ", ".join(f"{k}: {v:.0f}" for k, v in sorted(rss.items()))
    rows = [Row(f"memory: RSS growth, turn 1 -> turn {max(rss)}", 100 * (last - first) / first, "%",
                TARGETS["memory"], f"RSS MiB {steps}; statuses {mem['statuses']}")]
    cycle = mem["cycle"]
    if cycle in rss and max(rss) > cycle:  # every kind of turn seen once: what grows after that is kept per turn
        rows.append(Row(f"memory: RSS growth, turn {cycle} -> turn {max(rss)}", 100 * (last - rss[cycle]) / rss[cycle],
                        "%", note=f"from the end of the first cycle of {cycle} commands (each kind of turn seen once)"))
    return rows


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    if args.memory_child:
        print(json.dumps(memory_run(args.scene, args.turns)))
        return
    started = time.perf_counter()
    load = os.getloadavg()[0]
    rows: list[Row] = []
    with tempfile.TemporaryDirectory(prefix="bench-session-") as tmp_name:
        tmp = Path(tmp_name)
        if not args.skip_cold:
            rows += bench_cold(args, tmp)
        session, setup = _session(args.scene, speech=True)
        try:
            rows.append(Row("warm session set-up (in process, Whisper included)", setup, "s"))
            rows += bench_typed(args, session, tmp)
            rows += bench_spoken(args, session, tmp)
        finally:
            session.close()
    rows += bench_memory(args)
    print(f"\nsaygrasp session benchmark — commit {_commit()}, {cpu_description()}, load average {load:.2f} at start, "
          f"{os.getloadavg()[0]:.2f} at end, {time.perf_counter() - started:.0f} s in all\n")
    print(format_table(rows))


if __name__ == "__main__":
    main()
