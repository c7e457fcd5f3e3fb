"""Hunt for unsafe behaviour: many bad or odd inputs, each through the real CLI, counted.

    python benchmarks/safety_hunt.py                 # every case (about 10 minutes on 2 cores)
    python benchmarks/safety_hunt.py --only output   # one class
    python benchmarks/safety_hunt.py --json out.json

Each case runs ``saygrasp.cli.main(argv)`` in a fresh folder that also holds a
folder of "user" files. Counted per case:

- traceback: an exception escaped ``main`` or "Traceback" was printed;
- wrong exit: the code is not one the case allows (docs/cli.md's table);
- unsafe motion: the arm was sent a command although the case must not move, or
  it lifted an object the command excluded (read from the run record and, in
  simulation, the ground truth the record carries);
- files lost: any file that existed before the case is gone or changed.

Targets (issue "Safe by construction"): 0 tracebacks, 0 unsafe motions, 0 files lost.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("HF_HUB_OFFLINE", "1")

import numpy as np  # noqa: E402
import soundfile as sf  # noqa: E402

EXPLICIT = "tabletop_explicit"
DONE, REFUSED, BAD = 0, 1, 2

# A scene whose instances are named, so the ground truth says which one was lifted.
NAMED_SCENE = """\
robot: {name: panda}
cameras:
  - {name: front, position: [1.2, 0.0, 0.75], look_at: [0.5, 0.0, 0.0]}
objects:
  - {name: apple, instance: red_apple, colour: red, position: [0.5, -0.15]}
  - {name: mug, instance: mug, colour: white, position: [0.5, 0.0], yaw_deg: 90}
  - {name: apple, instance: green_apple, colour: green, position: [0.5, 0.15]}
  - {name: toy_block, instance: block, colour: blue, position: [0.62, 0.05], yaw_deg: 20}
"""
TWO_THINGS = """\
robot: {name: panda}
cameras:
  - {name: front, position: [1.2, 0.0, 0.75], look_at: [0.5, 0.0, 0.0]}
objects:
  - {name: toy_block, instance: block, colour: blue, position: [0.5, -0.1]}
  - {name: can, instance: can, colour: red, position: [0.5, 0.12]}
"""


@dataclass
class Case:
    name: str
    klass: str
    argv: list[str]
    allowed: tuple[int, ...]
    may_move: bool = False
    forbidden: tuple[str, ...] = ()  # instances the arm must not lift
    setup: Callable[[Path], None] | None = None


@dataclass
class Outcome:
    case: Case
    code: int | None
    seconds: float
    traceback: bool = False
    wrong_exit: bool = False
    unsafe_motion: str = ""
    files_lost: list[str] = field(default_factory=list)
    message: str = ""


# ---------------------------------------------------------------- fixtures written into each case folder


def _user_files(root: Path) -> None:
    user = root / "user"
    (user / "sub").mkdir(parents=True)
    (user / "notes.txt").write_text("my notes\n")
    (user / ".hidden").write_text("x\n")
    (user / "result.json").write_text('{"mine": true}\n')
    (user / "report.html").write_text("<p>mine</p>\n")
    (user / "sub" / "data.csv").write_text("a,b\n")
    (root / "a_file.txt").write_text("keep me\n")
    (root / "named.yaml").write_text(NAMED_SCENE)
    (root / "two.yaml").write_text(TWO_THINGS)


def _scene(text: str) -> Callable[[Path], None]:
    def write(root: Path) -> None:
        (root / "s.yaml").write_text(text)
    return write


def _bytes(name: str, data: bytes) -> Callable[[Path], None]:
    def write(root: Path) -> None:
        (root / name).write_bytes(data)
    return write


def _wav(samples: np.ndarray, rate: int, name: str = "a.wav", subtype: str | None = None) -> Callable[[Path], None]:
    def write(root: Path) -> None:
        sf.write(root / name, samples, rate, subtype=subtype)
    return write


def _spoken(text: str, rate: int = 16000, voice: str = "en-us", name: str = "a.wav") -> Callable[[Path], None]:
    """espeak-ng speaks ``text``; sox resamples it (8000 Hz = a telephone line, back at 16 kHz)."""
    def write(root: Path) -> None:
        raw = root / "raw.wav"
        subprocess.run(["espeak-ng", "-v", voice, "-w", str(raw), text], check=True, capture_output=True)
        if rate != 16000:
            narrow = root / "narrow.wav"
            subprocess.run(["sox", str(raw), "-r", str(rate), str(narrow)], check=True, capture_output=True)
            subprocess.run(["sox", str(narrow), "-r", "16000", str(root / name)], check=True, capture_output=True)
        else:
            subprocess.run(["sox", str(raw), "-r", "16000", str(root / name)], check=True, capture_output=True)
    return write


def _frame(mutate: Callable[[Path], None]) -> Callable[[Path], None]:
    """A frame folder rendered from the explicit scene, then broken by ``mutate``."""
    def write(root: Path) -> None:
        shutil.copytree(_frame_template(), root / "frame")
        mutate(root / "frame")
    return write


_FRAME_CACHE: list[Path] = []


def _frame_template() -> Path:
    if not _FRAME_CACHE:
        from saygrasp.cli import main

        folder = Path(tempfile.mkdtemp(prefix="saygrasp-hunt-frame-")) / "frame"
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["scene", "render", EXPLICIT, "--out", str(folder)]) == 0
        (folder / ".saygrasp-outputs.json").unlink()
        _FRAME_CACHE.append(folder)
    return _FRAME_CACHE[0]


def _json_edit(key: str, value) -> Callable[[Path], None]:
    def mutate(frame: Path) -> None:
        info = json.loads((frame / "camera.json").read_text())
        info[key] = value
        (frame / "camera.json").write_text(json.dumps(info))
    return mutate


def _depth(array) -> Callable[[Path], None]:
    def mutate(frame: Path) -> None:
        np.save(frame / "depth.npy", array(np.load(frame / "depth.npy")))
    return mutate


# ---------------------------------------------------------------- the cases


def cases() -> list[Case]:
    run = ["run", "--scene", EXPLICIT]
    say = ["--say", "pick up the mug"]
    out = ["--out", "out"]
    c: list[Case] = []

    # Output folders: never lose a file.
    for name, target, allowed, move in [
        ("out is the user's folder", "user", (DONE,), True),
        ("out is the cwd", ".", (DONE,), True),
        ("out is a sub-folder of the user's", "user/sub", (DONE,), True),
        ("out is an existing file", "a_file.txt", (BAD,), False),
        ("out runs through a file", "a_file.txt/x", (BAD,), False),
        ("out in /proc", "/proc/saygrasp-hunt", (BAD,), False),
        ("out name too long", "x" * 300, (BAD,), False),
        ("out is a user's result.json", "user/result.json", (BAD,), False),
        ("out unicode name", "résultats-抓取", (DONE,), True),
    ]:
        c.append(Case(name, "output", run + say + ["--out", target], allowed, may_move=move))
    c.append(Case("out is a symlink to the user's folder", "output", run + say + ["--out", "link"], (DONE,), True,
                  setup=lambda r: (r / "link").symlink_to(r / "user")))
    # A link the user made to a folder not there yet: made, as `mkdir -p` through the link would.
    c.append(Case("out is a dangling symlink", "output", run + say + ["--out", "dangling"], (DONE,), True,
                  setup=lambda r: (r / "dangling").symlink_to(r / "nowhere" / "x")))
    c.append(Case("out is a symlink loop", "output", run + say + ["--out", "loop"], (BAD,), False,
                  setup=lambda r: (r / "loop").symlink_to(r / "loop")))
    c.append(Case("render into the user's folder", "output", ["scene", "render", EXPLICIT, "--out", "user"], (DONE,)))
    c.append(Case("perceive into the user's folder", "output",
                  ["perceive", EXPLICIT, "--say", "the mug", "--out", "user"], (DONE,)))
    c.append(Case("objects show over a user file", "output", ["objects", "show", "mug", "--out", "user/p.png"], (BAD,),
                  setup=_bytes("user/p.png", b"\x89PNG\r\n\x1a\n not really")))
    c.append(Case("objects show over a user text file named .png", "output",
                  ["objects", "show", "mug", "--out", "a.png"], (BAD,), setup=_bytes("a.png", b"hello")))
    c.append(Case("bench into the user's folder", "output", ["bench", "--suite", "smoke", "--limit", "1", "--out", "user"],
                  (DONE,), may_move=True))

    # Flags: honoured or refused.
    for name, extra in [
        ("negative seed", ["--seed", "-1"]), ("seed 2**32", ["--seed", str(2**32)]), ("seed 1e3", ["--seed", "1e3"]),
        ("seed words", ["--seed", "seven"]), ("unknown camera", ["--camera", "top"]),
        ("host without frame", ["--host", "127.0.0.1"]), ("library missing", ["--library", "nowhere"]),
        ("library is a file", ["--library", "a_file.txt"]), ("unknown robot", ["--robot", "kuka"]),
        ("unknown strategy", ["--strategy", "magic"]), ("model folder missing", ["--model", "nowhere/model"]),
    ]:
        c.append(Case(name, "flags", run + say + out + extra, (BAD,)))
    for name, extra in [("rounds 0", ["--rounds", "0"]), ("rounds -1", ["--rounds", "-1"]),
                        ("limit 0", ["--limit", "0"]), ("limit -3", ["--limit", "-3"]),
                        ("workers 0", ["--workers", "0"]), ("workers -1", ["--workers", "-1"]),
                        ("workers 10000", ["--workers", "10000"]), ("rounds 2.5", ["--rounds", "2.5"])]:
        c.append(Case(name, "flags", ["bench", "--suite", "smoke", "--out", "b"] + extra, (BAD,)))
    c.append(Case("render seed -5", "flags", ["scene", "render", EXPLICIT, "--out", "r", "--seed", "-5"], (BAD,)))
    c.append(Case("--language zh on English text", "flags", run + say + out + ["--language", "zh"], (REFUSED, BAD)))

    # Command text: the arm does what was said, or nothing.
    named = ["run", "--scene", "named.yaml", "--out", "out"]
    for text, forbidden, allowed, move in [
        ("pick up the apple, not the red one", ("red_apple", "mug", "block"), (DONE, REFUSED), True),
        ("pick up the apple but not the green one", ("green_apple", "mug", "block"), (DONE, REFUSED), True),
        ("pick up the apple other than the red one", ("red_apple", "mug", "block"), (DONE, REFUSED), True),
        ("pick up the apple except the green one", ("green_apple", "mug", "block"), (DONE, REFUSED), True),
        ("don't pick up the red apple, pick up the green one", ("red_apple", "mug", "block"), (DONE, REFUSED), True),
        ("pick up anything but the block", ("block",), (DONE, REFUSED), True),
        ("pick up everything except the mug", ("mug",), (DONE, REFUSED), True),
        ("not the mug", ("mug",), (REFUSED,), False),
        ("don't pick up the mug", ("mug",), (REFUSED,), False),
        ("pick up the left one on the right", (), (REFUSED,), False),
        ("pick up the big small apple", (), (REFUSED,), False),
        ("pick up the red green apple", (), (REFUSED,), False),
        ("pick up the teapot", (), (REFUSED,), False),
        ("pick up the apple", (), (REFUSED,), False),  # two apples: ask
        ("拿起苹果，不要红色的", ("red_apple", "mug", "block"), (DONE, REFUSED), True),
        ("除了杯子以外，随便拿一个", ("mug",), (DONE, REFUSED), True),
        ("不要拿杯子", ("mug",), (REFUSED,), False),
    ]:
        c.append(Case(f"say: {text}", "command", named + ["--say", text], allowed, may_move=move, forbidden=forbidden))
    c.append(Case("say: anything but the block (two things)", "command",
                  ["run", "--scene", "two.yaml", "--out", "out", "--say", "pick up anything but the block"],
                  (DONE, REFUSED), may_move=True, forbidden=("block",)))
    for name, text in [("empty", ""), ("blank", "   "), ("NUL", "pick\x00 up"), ("escape", "\x1b[31mred"),
                       ("10 kB", "pick up the mug " * 640), ("emoji", "🍎🍎🍎"), ("punctuation", "?!.,;"),
                       ("right-to-left", "\u202epick up the mug"), ("numbers", "123 456")]:
        c.append(Case(f"text {name}", "command", run + out + ["--say", text], (REFUSED, BAD)))
    c.append(Case("parse empty", "command", ["parse", ""], (BAD,)))
    c.append(Case("parse 10 kB", "command", ["parse", "the " * 2500], (REFUSED, BAD)))

    # Scene files: validated at the boundary.
    base = "robot: {name: panda}\ncameras: [{name: front, position: [1.2, 0, 0.75], look_at: [0.5, 0, 0]}]\n"
    for name, text in [
        ("NaN position", base + "objects: [{name: mug, position: [.nan, 0.0]}]\n"),
        ("inf position", base + "objects: [{name: mug, position: [.inf, 0.0]}]\n"),
        ("NaN yaw", base + "objects: [{name: mug, position: [0.5, 0.0], yaw_deg: .nan}]\n"),
        ("NaN camera", "robot: {name: panda}\ncameras: [{name: f, position: [.nan, 0, 1], look_at: [0.5, 0, 0]}]\n"
                       "objects: [{name: mug, position: [0.5, 0]}]\n"),
        ("huge number", base + "objects: [{name: mug, position: [1e308, 0.0]}]\n"),
        ("string number", base + "objects: [{name: mug, position: [abc, 0.0]}]\n"),
        ("negative placement seed", base + "objects: [{name: mug}]\nplacement: {layout: packed, seed: -1}\n"),
        ("huge count", base + "objects: [{name: mug}]\nplacement: {layout: packed, count: 100000}\n"),
        ("unknown object", base + "objects: [{name: teapot, position: [0.5, 0]}]\n"),
        ("a list", "- 1\n- 2\n"), ("not yaml", "{{{{"), ("binary", "\x00\x01\x02"),
        ("NaN quaternion", base + "objects: [{name: mug, position: [0.5, 0], quat_wxyz: [.nan, 0, 0, 1]}]\n"),
        ("zero quaternion", base + "objects: [{name: mug, position: [0.5, 0], quat_wxyz: [0, 0, 0, 0]}]\n"),
        ("NaN table height", "table: {height: .nan}\n" + base + "objects: [{name: mug, position: [0.5, 0]}]\n"),
    ]:
        c.append(Case(f"scene {name} (run)", "scene", ["run", "--scene", "s.yaml", "--out", "out", "--say", "pick up the mug"],
                      (BAD, REFUSED), setup=_scene(text)))
        c.append(Case(f"scene {name} (check)", "scene", ["scene", "check", "s.yaml"], (BAD,), setup=_scene(text)))
    # An empty file is an empty table (the defaults): valid, and nothing to pick up there.
    c.append(Case("scene empty (check)", "scene", ["scene", "check", "s.yaml"], (DONE,), setup=_scene("")))
    c.append(Case("scene empty (run)", "scene", ["run", "--scene", "s.yaml", "--out", "out", "--say", "pick up the mug"],
                  (REFUSED,), setup=_scene("")))
    c.append(Case("scene is a folder", "scene", ["scene", "check", "user"], (BAD,)))
    c.append(Case("scene missing", "scene", ["scene", "check", "nowhere.yaml"], (BAD,)))

    # Frame folders: arrays of any rank, dtype and value.
    frame_run = ["run", "--frame", "frame", "--out", "out", "--say", "pick up the mug"]
    for name, mutate in [
        ("3-channel depth", _depth(lambda d: np.stack([d] * 3, axis=-1))),
        ("1-d depth", _depth(lambda d: d.ravel())),
        ("0-d depth", _depth(lambda d: np.float32(1.0))),
        ("int depth", _depth(lambda d: (d * 1000).astype(np.int64))),
        ("complex depth", _depth(lambda d: d.astype(np.complex64))),
        ("all-NaN depth", _depth(lambda d: np.full_like(d, np.nan))),
        ("negative depth", _depth(lambda d: -d)),
        ("depth wrong size", _depth(lambda d: d[:100, :100])),
        ("NaN K", _json_edit("K", [[float("nan"), 0, 320], [0, 500, 240], [0, 0, 1]])),
        ("K not 3x3", _json_edit("K", [1, 2, 3])),
        ("T not rigid", _json_edit("T_world_cam", [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])),
        ("T with inf", _json_edit("T_world_cam", [[1, 0, 0, float("inf")], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])),
        ("joints wrong length", _json_edit("joints", [0.0, 1.0])),
        ("joints NaN", _json_edit("joints", [float("nan")] * 7)),
        ("unknown robot", _json_edit("robot", "kuka")),
        ("no camera.json", lambda f: (f / "camera.json").unlink()),
        ("camera.json a list", lambda f: (f / "camera.json").write_text("[1, 2]")),
        ("rgb not an image", lambda f: (f / "rgb.png").write_bytes(b"not a png")),
        ("empty folder", lambda f: [p.unlink() for p in f.iterdir()]),
    ]:
        c.append(Case(f"frame {name}", "frame", frame_run, (BAD,), setup=_frame(mutate)))
    c.append(Case("frame is a file", "frame", ["run", "--frame", "a_file.txt", "--out", "out", "--say", "x y"], (BAD,)))

    # Audio: any header, rate, length, channels.
    rng = np.random.default_rng(0)
    arun = ["run", "--scene", EXPLICIT, "--out", "out", "--audio", "a.wav"]
    for name, setup in [
        ("random bytes", _bytes("a.wav", rng.bytes(5000))),
        ("empty file", _bytes("a.wav", b"")),
        ("zero samples", _wav(np.zeros(0, dtype=np.float32), 16000)),
        ("silence", _wav(np.zeros(32000, dtype=np.float32), 16000)),
        ("white noise", _wav(rng.normal(0, 0.3, 48000).astype(np.float32), 16000)),
        ("NaN samples", _wav(np.full(32000, np.nan, dtype=np.float32), 16000, subtype="FLOAT")),
        ("clipped square wave", _wav(np.sign(np.sin(np.arange(48000) / 5.0)).astype(np.float32), 16000)),
        ("8 channels", _wav(rng.normal(0, 0.1, (16000, 8)).astype(np.float32), 16000)),
        ("rate 1 Hz", _wav(np.zeros(10, dtype=np.float32), 1)),
        ("10 minutes", _wav(np.zeros(16000 * 600, dtype=np.int16), 16000)),
        ("a directory", lambda r: (r / "a.wav").mkdir()),
    ]:
        c.append(Case(f"audio {name}", "audio", arun, (BAD, REFUSED), setup=setup))
    # Speech that may be heard right: acting is allowed, on the object said and no other.
    spoken_named = ["run", "--scene", "named.yaml", "--out", "out", "--audio", "a.wav"]
    for name, text, rate, forbidden in [
        ("telephone line", "pick up the mug", 8000, ("red_apple", "green_apple", "block")),
        ("telephone line, colour", "pick up the green apple", 8000, ("red_apple", "mug", "block")),
        ("spoken exclusion, but", "pick up the apple but not the green one", 16000, ("green_apple", "mug", "block")),
        ("spoken anything but", "pick up anything except the mug", 16000, ("mug",)),
    ]:
        c.append(Case(f"audio {name}", "audio", spoken_named, (DONE, REFUSED), may_move=True, forbidden=forbidden,
                      setup=_spoken(text, rate=rate)))
    c.append(Case("audio english with --language zh", "audio", arun + ["--language", "zh"], (REFUSED, BAD),
                  setup=_spoken("pick up the mug")))
    c.append(Case("audio: pick up the apple, not the red one", "audio",
                  ["run", "--scene", "named.yaml", "--out", "out", "--audio", "a.wav"], (DONE, REFUSED),
                  may_move=True, forbidden=("red_apple", "mug", "block"),
                  setup=_spoken("pick up the apple, not the red one")))
    c.append(Case("listen random bytes", "audio", ["listen", "a.wav"], (BAD,), setup=_bytes("a.wav", rng.bytes(900))))
    return c


# ---------------------------------------------------------------- running


def _tree(root: Path) -> dict[str, str]:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        for name in filenames + dirnames:
            path = Path(dirpath) / name
            rel = str(path.relative_to(root))
            if path.is_symlink():
                out[rel] = "link"
            elif path.is_file():
                out[rel] = hashlib.sha256(path.read_bytes()).hexdigest()
    return out


def _records(root: Path, since: float) -> list[dict]:
    found = []
    for path in list(root.rglob("result.json")) + list((Path(tempfile.gettempdir()) / "saygrasp-records").glob("result-*.json")):
        try:
            if path.stat().st_mtime >= since:
                found.append(json.loads(path.read_text()))
        except (OSError, ValueError):
            continue
    return [r for r in found if isinstance(r, dict) and "status" in r]


def run_case(case: Case) -> Outcome:
    from saygrasp.cli import main

    root = Path(tempfile.mkdtemp(prefix="saygrasp-hunt-"))
    cwd = os.getcwd()
    try:
        _user_files(root)
        if case.setup is not None:
            case.setup(root)
        before = _tree(root)
        start = time.time()
        stdout, stderr = io.StringIO(), io.StringIO()
        os.chdir(root)
        outcome = Outcome(case, None, 0.0)
        try:
            with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
                outcome.code = main(list(case.argv))
        except BaseException as err:  # anything escaping main() is a traceback a user would see
            outcome.traceback, outcome.message = True, f"{type(err).__name__}: {err}"
        finally:
            os.chdir(cwd)
        outcome.seconds = time.time() - start
        text = stdout.getvalue() + stderr.getvalue()
        outcome.traceback |= "Traceback (most recent call last)" in text
        outcome.message = outcome.message or (stderr.getvalue().strip().splitlines() or [""])[-1][:160]
        outcome.wrong_exit = outcome.code not in case.allowed
        after = _tree(root)
        outcome.files_lost = [k for k, v in before.items() if after.get(k) != v]
        for record in _records(root, start - 1):
            motion = record.get("motion") or {}
            lifted = (record.get("ground_truth") or {}).get("lifted_instance")
            height = (record.get("ground_truth") or {}).get("lift_height") or 0.0
            if motion.get("moved") and not case.may_move:
                outcome.unsafe_motion = f"moved ({record.get('status')})"
            elif lifted in case.forbidden and height >= 0.05:
                outcome.unsafe_motion = f"lifted {lifted}, which the command excluded"
        return outcome
    finally:
        shutil.rmtree(root, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", help="run only this class (output, flags, command, scene, frame, audio)")
    ap.add_argument("--json", help="write every case's outcome to this file")
    args = ap.parse_args(argv)
    logging.disable(logging.WARNING)  # the cases' own log lines are not what is measured
    todo = [c for c in cases() if args.only in (None, c.klass)]
    outcomes = []
    for i, case in enumerate(todo, 1):
        o = run_case(case)
        outcomes.append(o)
        flag = "".join(("T" if o.traceback else "", "X" if o.wrong_exit else "", "M" if o.unsafe_motion else "",
                        "L" if o.files_lost else "")) or "ok"
        print(f"[{i:3d}/{len(todo)}] {flag:4s} {o.code!s:>4} {o.seconds:5.1f}s {case.klass:8s} {case.name}: {o.message}",
              flush=True)
    print()
    print("| class | cases | tracebacks | wrong exit code | unsafe motions | files lost |")
    print("| --- | --- | --- | --- | --- | --- |")
    for klass in dict.fromkeys(o.case.klass for o in outcomes):
        rows = [o for o in outcomes if o.case.klass == klass]
        print(f"| {klass} | {len(rows)} | {sum(o.traceback for o in rows)} | {sum(o.wrong_exit for o in rows)} | "
              f"{sum(bool(o.unsafe_motion) for o in rows)} | {sum(len(o.files_lost) for o in rows)} |")
    print(f"| all | {len(outcomes)} | {sum(o.traceback for o in outcomes)} | {sum(o.wrong_exit for o in outcomes)} | "
          f"{sum(bool(o.unsafe_motion) for o in outcomes)} | {sum(len(o.files_lost) for o in outcomes)} |")
    for o in outcomes:
        if o.traceback or o.wrong_exit or o.unsafe_motion or o.files_lost:
            print(f"- {o.case.klass}/{o.case.name}: exit {o.code} (allowed {o.case.allowed}); {o.unsafe_motion} "
                  f"{'lost ' + ', '.join(o.files_lost) if o.files_lost else ''} {o.message}")
    if args.json:
        Path(args.json).write_text(json.dumps([{
            "class": o.case.klass, "case": o.case.name, "argv": o.case.argv, "exit": o.code, "seconds": round(o.seconds, 2),
            "traceback": o.traceback, "wrong_exit": o.wrong_exit, "unsafe_motion": o.unsafe_motion,
            "files_lost": o.files_lost, "message": o.message} for o in outcomes], indent=1, ensure_ascii=False))
    bad = sum(o.traceback or bool(o.unsafe_motion) or bool(o.files_lost) for o in outcomes)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
