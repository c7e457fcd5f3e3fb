"""Listen while looking: speech end -> grasp chosen, one after the other and overlapped, in one run.

    python benchmarks/bench_listen_look.py                 # 6 recordings x 2 repeats x 6 ways (~4 min)
    python benchmarks/bench_listen_look.py --repeats 1 --windows 30

One warm session on the demo scene (``Session(..., config=PipelineConfig(execute=False))``: every
turn plans the pick and stops before the arm moves, so each turn sees the same table). The
recordings: the demo scene's commands spoken by espeak-ng (en-us) at 120 wpm (2.2-3.6 s, the "3 s
English commands" of issue 19) and the bundled ``demo_command.wav`` (2.8 s). Each is run three ways:

- ``sequential``: the recogniser, then perception (``Session(look_while_listening=False)``);
- ``overlapped``: the recording is complete when the turn starts; perception's look runs on a worker
  thread while the recogniser works (``Session`` default);
- ``live``: the recording is played in real time: ``Session.listening()`` is called when the voice
  begins (``speech.microphone.voice_began`` on the audio so far, 0.3 s steps, as the microphone
  does), the turn when the recording ends (push-to-talk released as the speech ends). Speech end ->
  grasp chosen is the turn's wall time;
- ``end-pointed``: the microphone's own path (``Microphone.record`` over a stream that plays the
  recording, then quiet, in real time): the look begins with the voice, recognition at the first
  pause of ``PAUSE_S`` (``Session.paused``, app/hear_ahead.py), and the capture ends ``END_SILENCE_S``
  after the speech. Speech end (the recording's last sample) -> grasp chosen, and end of capture ->
  grasp chosen.

("scene_check" is the wait for the look and the spoken command checked against it, app/interpret.py;
"perception" the decision on the look), and with two encoder windows: Whisper's 30 s and 8 s (``Recognizer.window_seconds``; the accuracy
of each is measured by benchmarks/bench_speech.py, docs/benchmarks.md). Prints a table with the
means, the worst, the recogniser's and perception's share, and each way's ratio to the sequential
30 s baseline measured in the same process.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_session import COMMANDS, DEMO_SCENE, DEMO_WAV, _commit, _load  # noqa: E402

from saygrasp.eval.machine import cpu_description  # noqa: E402
from saygrasp.speech.microphone import END_SILENCE_S  # noqa: E402

STEP_S = 0.3  # the microphone checks for voice every 3 chunks of 0.1 s
TARGETS = {"issue 19": 0.8, "issue 18": 1.0}
STAGES = ("speech", "scene_check", "perception", "grasp", "motion")


@dataclass(frozen=True)
class Recording:
    path: Path
    samples: object  # float32 mono at 16 kHz
    seconds: float
    voice_at: float  # seconds into the recording when voice_began first holds


def recordings(folder: Path) -> list[Recording]:
    from saygrasp.speech.audio import load_audio
    from saygrasp.speech.microphone import voice_began
    from saygrasp.speech.tts import speak

    paths = [speak(text, folder / f"cmd{i}.wav", speed=120) for i, text in enumerate(COMMANDS)] + [DEMO_WAV]
    out = []
    for p in paths:
        audio = load_audio(p)
        samples, rate = audio.samples, audio.sample_rate
        step = int(STEP_S * rate)
        at = next((k / rate for k in range(step, len(samples) + step, step) if voice_began(samples[:k], rate)),
                  len(samples) / rate)
        out.append(Recording(p, samples, len(samples) / rate, at))
    return out


class PlayedStream:
    """sounddevice's InputStream, playing ``samples`` then 3 s of quiet in real time (``read`` blocks as
    a microphone does); ``speech_end`` is the wall time its last sample of ``samples`` was delivered."""

    def __init__(self, samples, rate: int) -> None:
        import numpy as np

        # A room's quiet under it all (a microphone never gives the synthetic voice's digital silence).
        played = np.concatenate([samples, np.zeros(int(3.0 * rate))])
        played = played + 0.002 * np.random.default_rng(0).standard_normal(len(played))
        self.samples, self.n, self.at = played.astype(np.float32), len(samples), 0
        self.rate, self.start, self.speech_end = rate, time.perf_counter(), None

    def __enter__(self):
        self.start = time.perf_counter()
        return self

    def __exit__(self, *_):
        return False

    def read(self, n: int):
        self.at += n
        time.sleep(max(0.0, self.start + self.at / self.rate - time.perf_counter()))
        if self.speech_end is None and self.at >= self.n:
            self.speech_end = self.start + self.n / self.rate
        return self.samples[self.at - n:self.at].reshape(-1, 1), False


def endpointed_turn(session, rec: Recording) -> dict:
    """The microphone's path (``Microphone.record``, end-pointed after END_SILENCE_S of quiet): the look
    begins with the voice, recognition at the first pause (``Session.paused``), the turn at the end."""
    from saygrasp.speech.microphone import Microphone

    stream = PlayedStream(rec.samples, 16_000)

    class Device:
        @staticmethod
        def InputStream(**_):
            return stream

    audio = Microphone(_sd=Device()).record(on_voice=session.listening, on_pause=session.paused)
    endpoint = time.perf_counter()
    result = session.turn(audio)
    done = time.perf_counter()
    return {"wall": done - stream.speech_end, "after_endpoint": done - endpoint, "status": result.status,
            "heard": result.heard, "timings": dict(result.timings)}


def one_turn(session, rec: Recording, way: str) -> dict:
    """One spoken turn: wall seconds from the speech's end to the grasp chosen, with stage timings."""
    session.look_while_listening = way != "sequential"
    if way == "end-pointed":
        return endpointed_turn(session, rec)
    if way == "live":
        start = time.perf_counter()
        time.sleep(rec.voice_at)
        session.listening()  # the voice began: look while the rest is said
        time.sleep(max(0.0, start + rec.seconds - time.perf_counter()))
    t0 = time.perf_counter()
    result = session.turn(rec.path)
    return {"wall": time.perf_counter() - t0, "status": result.status, "heard": result.heard,
            "timings": dict(result.timings)}


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=2, help="runs of every recording in every way")
    p.add_argument("--windows", type=float, nargs="+", default=[30.0, 8.0], help="encoder windows (s)")
    args = p.parse_args(argv)

    from saygrasp.app.config import PipelineConfig
    from saygrasp.app.session import Session

    print(f"commit {_commit()}; {cpu_description()}; {_load()} at the start", flush=True)
    session = Session(DEMO_SCENE, config=PipelineConfig(execute=False))
    try:
        session.preload(speech=True)
        with tempfile.TemporaryDirectory(prefix="saygrasp-listen-look-") as tmp:
            recs = recordings(Path(tmp))
            print("recordings: " + ", ".join(f"{r.path.name} {r.seconds:.1f} s (voice at {r.voice_at:.1f} s)"
                                             for r in recs), flush=True)
            ways = [(w, way) for w in args.windows for way in ("sequential", "overlapped", "live", "end-pointed")]
            runs: dict[tuple[float, str], list[dict]] = {k: [] for k in ways}
            for _ in range(args.repeats):
                for rec in recs:
                    for window, way in ways:  # interleaved, so a load change hits every way alike
                        session.pipeline.recognizer.window_seconds = None if window >= 30 else window
                        runs[(window, way)].append(one_turn(session, rec, way))
    finally:
        session.close()
    base = statistics.fmean(t["wall"] for t in runs[(args.windows[0], "sequential")])
    print(f"\n{_load()} at the end; {len(recs)} recordings x {args.repeats}\n")
    print("| window | way | speech end -> grasp chosen, mean (s) | max (s) | planned | "
          + " | ".join(f"{s} (ms)" for s in STAGES) + " | / sequential 30 s |")
    print("|" + "---|" * (6 + len(STAGES)))
    for (window, way), turns in runs.items():
        walls = [t["wall"] for t in turns]
        stages = " | ".join(f"{1000 * statistics.fmean(t['timings'].get(s, 0.0) for t in turns):.0f}" for s in STAGES)
        ok = sum(t["status"] == "success" for t in turns)
        print(f"| {window:.0f} s | {way} | {statistics.fmean(walls):.3f} | {max(walls):.3f} | {ok}/{len(turns)} | "
              f"{stages} | {statistics.fmean(walls) / base:.2f} |")
    for (window, way), turns in runs.items():
        if way == "end-pointed":
            after = [t["after_endpoint"] for t in turns]
            print(f"{window:.0f} s, end-pointed: the capture ends {END_SILENCE_S} s after the speech; from there to the "
                  f"grasp chosen {statistics.fmean(after):.3f} s mean, {max(after):.3f} s max")
    print("\ntargets: " + ", ".join(f"{k} <= {v} s" for k, v in TARGETS.items()))
    heard = {t["heard"] for turns in runs.values() for t in turns}
    print(f"readings: {sorted(heard)}")


if __name__ == "__main__":
    main()
