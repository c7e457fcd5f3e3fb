"""`saygrasp session`: one world, many turns, questions answered (issue 18, sections 1, 4 and 5).

The long test drives the session's stdin loop (``cli.session.run_loop``) over the real engine on the
demo scene (two red apples either side of the mug) and reads the simulator's ground truth to check
what moved; the session itself never reads it. Directions are the speaker's (``core.spatial``): the
speaker faces the robot across the table, so "left" is world -y, "in front of me" is toward +x.
"""

from __future__ import annotations

import io
import json
import threading
import os
import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from saygrasp.app.dialogue import Candidate, Dialogue, merge
from saygrasp.app.session import TurnResult
from saygrasp.cli.session import MAX_LINE_CHARS, check_line, run_loop
from saygrasp.core.command import Command, NounPhrase, Selector
from fake_microphone import played_device

DEMO = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))
APPLE = NounPhrase(head="apple", colours=("red",), object_names=("apple",), words="the red apple")
ONE = NounPhrase(head="one", object_names=("apple",), words="the left one")


class FakeSession:
    """A session without models: records the utterances it was given."""

    def __init__(self) -> None:
        self.turns, self.heard, self.held, self.stopped = 0, [], None, False

    def turn(self, utterance, on_event=None, resume=True):
        if resume:
            self.resume()
        self.turns += 1
        self.heard.append(utterance)
        return TurnResult(turn=self.turns, heard=str(utterance), status="refused", reason="fake")

    def stop(self) -> None:
        self.stopped = True

    def resume(self) -> None:
        self.stopped = False


def _loop(lines: bytes, session=None) -> tuple[int, list[dict], FakeSession]:
    session = session or FakeSession()
    out = io.StringIO()
    code = run_loop(session, io.BytesIO(lines), out)
    return code, [json.loads(line) for line in out.getvalue().splitlines()], session


def test_garbage_lines_are_refused_and_the_session_goes_on(tmp_path):
    wav = tmp_path / "cmd.wav"
    wav.write_bytes(b"RIFF")
    lines = (b"\xff\xfe\x00binary\x80\n" + b"a" * 1_000_000 + b"\n" + b"pick up \x1b[31mthe apple\n" + b"\n"
             + b"@" + str(tmp_path / "missing.wav").encode() + b"\n" + b"@" + str(wav).encode() + b"\n"
             + "把红色的苹果拿起来\n".encode() + b"pick up the red apple\n")
    code, turns, session = _loop(lines)
    assert code == 0  # end of input: done
    assert [t["status"] for t in turns] == ["refused"] * 7  # four refused by the loop, three by the fake
    assert "not UTF-8" in turns[0]["reason"]
    assert "at most" in turns[1]["reason"]
    assert "control or invisible characters" in turns[2]["reason"]
    assert "no recording" in turns[3]["reason"]
    # the good lines reached the session, the recording as a path; the blank line was skipped
    assert session.heard == [wav, "把红色的苹果拿起来", "pick up the red apple"]
    assert [t["turn"] for t in turns] == [1, 2, 3, 4, 5, 6, 7]


def test_quit_ends_the_session_and_ctrl_c_stops_the_arm():
    code, _, session = _loop(b"pick up the can\nquit\npick up the mug\n")
    assert code == 0 and session.heard == ["pick up the can"]

    class Interrupted(FakeSession):
        def turn(self, utterance, on_event=None, resume=True):
            raise KeyboardInterrupt

    code, _, session = _loop(b"pick up the can\n", Interrupted())
    assert code == 130 and session.stopped


def test_check_line_limits():
    assert check_line(b"x" * MAX_LINE_CHARS + b"\n")[0] is not None
    assert check_line(b"x" * (MAX_LINE_CHARS + 1))[0] is None
    assert check_line("  把它放在我的前面\t\r\n".encode())[0] == "把它放在我的前面"


def test_an_answer_refines_the_pending_command():
    pending = Command(action="pick", target=APPLE, text="pick up the red apple")
    answer = Command(action="pick", target=ONE, selector=Selector(kind="superlative", superlative="leftmost"))
    merged = merge(pending, answer, "the left one")
    assert merged.target.head == "apple" and merged.target.colours == ("red",)
    assert merged.selector.superlative == "leftmost" and merged.status == "ok"

    dialogue = Dialogue()
    # best candidate on the speaker's left (world -y), the other on the right
    dialogue.ask(pending, "which one?", [Candidate(3, np.array([0.5, -0.15, 0.05])),
                                         Candidate(2, np.array([0.5, 0.16, 0.05]))])
    empty = Command(action="pick", target=NounPhrase(head=""), status="rejected", message="no object")
    other = dialogue.read("No, the other one.", empty)
    assert other.kind == "command" and other.answer and other.command.selector.superlative == "rightmost"
    assert dialogue.read("yes", empty).command.selector.superlative == "leftmost"
    assert dialogue.read("cancel", empty).kind == "cancel" and dialogue.read("no", empty).kind == "cancel"
    new = Command(action="pick", target=NounPhrase(head="banana", object_names=("banana",)))
    assert dialogue.read("pick up the banana", new).command is new  # a new command drops the question
    dialogue.clear()
    assert dialogue.read("the other one", empty).kind == "unclear"  # nothing was asked
    banana = Command(action="pick", target=NounPhrase(head="banana", colours=("blue",), object_names=("banana",)))
    dialogue.ask(banana, "I see no blue banana, but there is a yellow banana: do you mean the yellow banana?",
                 seen_colours=("yellow",))
    assert dialogue.read("yes", empty).command.target.colours == ("yellow",)


@pytest.mark.slow
def test_a_session_on_the_demo_scene(tmp_path):
    from saygrasp.app.session import Session
    from saygrasp.sim import ground_truth as gt

    session = Session(DEMO)
    try:
        session.preload()
        world = session.world
        start = gt.object_poses(world)
        q0 = session.driver.joint_positions().copy()

        def turns(*lines: str) -> list[dict]:
            code, out, _ = _loop("".join(f"{line}\n" for line in lines).encode(), session)
            assert code == 0  # end of input ends it with 0
            return out

        asked, cancelled = turns("pick up the red apple", "cancel")
        assert asked["status"] == "asked" and asked["question"] and len(asked["candidates"]) == 2
        assert cancelled["status"] == "refused"
        moved = {k: np.linalg.norm(v[:3, 3] - start[k][:3, 3]) for k, v in gt.object_poses(world).items()}
        assert max(moved.values()) < 0.005 and np.allclose(session.driver.joint_positions(), q0, atol=0.01)

        asked, left = turns("pick up the red apple", "the left one")
        assert asked["status"] == "asked"
        assert left["status"] == "success" and left["holding"] == "apple", left
        poses = gt.object_poses(world)
        # the left apple (speaker's left = world -y) is the one in the air; the right one did not move
        assert left["target"]["position"][1] < 0
        assert poses["red_apple_left"][2, 3] > start["red_apple_left"][2, 3] + 0.08
        assert np.linalg.norm(poses["red_apple_right"][:3, 3] - start["red_apple_right"][:3, 3]) < 0.005

        placed, unknown, absent = turns("put it in front of me", "pick up the teapot", "pick up the bowl")
        assert placed["status"] == "success" and placed["holding"] is None, placed
        after = gt.object_poses(world)["red_apple_left"]
        assert abs(after[2, 3] - start["red_apple_left"][2, 3]) < 0.02  # on the table again
        assert after[0, 3] > start["red_apple_left"][0, 3] + 0.05  # nearer the speaker (+x)
        assert unknown["status"] == "refused" and "teapot" in unknown["reason"]
        assert absent["status"] == "refused", absent  # no bowl in view: nothing moved, the session goes on

        asked, other = turns("pick up the red apple", "no, the other one")
        assert asked["status"] == "asked", asked
        best, runner_up = (np.array(c["position"]) for c in asked["candidates"])
        assert other["status"] == "success", other
        chosen = np.array(other["target"]["position"])
        assert np.linalg.norm(chosen - runner_up) < 0.03 < np.linalg.norm(chosen - best)
    finally:
        session.close()


@pytest.mark.slow
def test_the_command_line_session_speaks_json(tmp_path):
    """Garbage, a missing and a corrupt recording are refused; a good recording is heard and run; EOF is 0."""
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    corrupt = tmp_path / "corrupt.wav"
    corrupt.write_bytes(b"RIFF\x00\x00not a wave file")
    stdin = (b"pick up the teapot\n\xff\xfe\n" + b"x" * 10_000 + b"\n@" + str(tmp_path / "no.wav").encode()
             + b"\n@" + str(corrupt).encode() + b"\n@" + str(DEMO.with_name("demo_command.wav")).encode()
             + b"\nyes\n")
    # --mic where no microphone can record (no sounddevice or no device, as on CI): said, and typing goes on
    done = subprocess.run([sys.executable, "-m", "saygrasp", "session", "--json", "--mic", "--scene", str(DEMO)],
                          input=stdin, capture_output=True, timeout=300, env=env, check=False)
    assert done.returncode == 0, done.stderr.decode()[-2000:]
    turns = [json.loads(line) for line in done.stdout.decode().splitlines()]
    assert [t["turn"] for t in turns] == [1, 2, 3, 4, 5, 6, 7]
    assert all(t["status"] == "refused" for t in turns[:5])
    # the bundled recording says "pick up the red apple left of the mug": the apple on the speaker's left.
    # Where the recogniser's words were corrected (one CPU's reading: "left on the mug"), the session
    # says what it will do and waits for the "yes"; otherwise it acts at once and the "yes" answers nothing.
    spoken = turns[5]
    assert "red apple" in spoken["heard"].lower(), spoken
    if spoken["status"] == "asked":
        assert "Shall I?" in spoken["question"] and "red apple" in spoken["question"], spoken
        assert spoken["holding"] is None  # nothing moved before the yes
        spoken = turns[6]
    else:
        assert turns[6]["status"] == "asked" and "no question" in turns[6]["question"], turns[6]
    assert spoken["status"] == "success", spoken
    assert spoken["target"]["position"][1] < 0 and spoken["holding"] == "apple"
    assert set(turns[0]) >= {"turn", "heard", "command", "status", "question", "target", "grasp", "timings"}
    assert "teapot" in turns[0]["reason"]
    assert b"session ready" in done.stderr and b"no microphone" in done.stderr


class _StopsDuringMotion:
    """The real session, with "stop" typed on its stdin once the arm has been moving for a moment."""

    def __init__(self, session, stdin_writer: int) -> None:
        self.session, self.writer, self.sent = session, stdin_writer, False

    def __getattr__(self, name):
        return getattr(self.session, name)

    def turn(self, utterance, on_event=None, resume=True):
        def on_event(kind, data):
            if kind == "view" and data["sim_time"] > self.started + 0.3 and not self.sent:
                self.sent = True
                os.write(self.writer, b"stop\nquit\n")  # stop acts at once; quit waits for the turn
            if kind == "stage" and data["stage"] == "execution":
                self.started = self.session.driver.sim_time

        self.started = float("inf")
        return self.session.turn(utterance, on_event=on_event, resume=resume)


@pytest.mark.slow
def test_stop_confirm_and_follow_ups_on_the_demo_scene():
    """'stop' typed during a motion halts it and the session goes on; an uncertain decision waits for
    yes / no; a follow-up with no verb takes the last command's action and destination."""
    from saygrasp.app.session import Session
    from saygrasp.sim import ground_truth as gt

    session = Session(DEMO)
    try:
        session.preload()
        world = session.world
        start = gt.object_poses(world)

        read, write = os.pipe()
        wrapped = _StopsDuringMotion(session, write)
        os.write(write, b"pick up the banana\n")
        stdin, out = os.fdopen(read, "rb"), io.StringIO()
        code = run_loop(wrapped, stdin, out)
        os.close(write)  # EOF ends the loop's reader thread; only then may its file be closed
        time.sleep(0.3)
        stdin.close()
        stopped = json.loads(out.getvalue().splitlines()[0])
        assert code == 0 and stopped["status"] == "stopped", stopped
        assert session.held is None and session.driver.halted  # held still, until the next turn
        q_stop = session.driver.joint_positions()
        banana = gt.object_poses(world)["banana"]
        assert np.linalg.norm(banana[:3, 3] - start["banana"][:3, 3]) < 0.005  # not reached, not touched

        again = session.turn("pick up the banana")  # the next command moves again, from where it stopped
        assert again.status == "success" and again.holding == "banana", again
        assert not np.allclose(session.driver.joint_positions(), q_stop, atol=0.05)
        placed = session.turn("put it in front of me")
        assert placed.status == "success" and placed.holding is None, placed

        follow = session.turn("now the can")  # no verb: put the can in front of me too
        assert follow.command["action"] == "place" and follow.command["destination"]["kind"] == "in_front_of"
        assert follow.status == "success" and follow.holding is None, follow
        can = gt.object_poses(world)["can"]
        assert can[0, 3] > start["can"][0, 3] + 0.05  # nearer the speaker (+x)

        session.confirm_margin = 10.0  # every choice with a runner-up is "uncertain" now
        before = gt.object_poses(world)
        asked = session.turn("pick up the red apple right of the mug")
        assert asked.status == "asked" and "Shall I?" in asked.question and "red apple" in asked.question, asked
        refused = session.turn("no")
        assert refused.status == "refused" and session.planned is None
        moved = {k: np.linalg.norm(v[:3, 3] - before[k][:3, 3]) for k, v in gt.object_poses(world).items()}
        assert max(moved.values()) < 0.005
        assert session.turn("pick up the red apple right of the mug").status == "asked"
        yes = session.turn("yes")
        assert yes.status == "success" and yes.holding == "apple", yes
        assert gt.object_poses(world)["red_apple_right"][2, 3] > before["red_apple_right"][2, 3] + 0.08
    finally:
        session.close()


@pytest.mark.slow
def test_a_session_on_a_camera_frame_is_a_dry_run(tmp_path):
    """--frame without --host: every command is planned on the folder's frame and nothing moves; the
    frame is read again each turn; --host without --frame is refused before anything loads."""
    from saygrasp.app.session import Session
    from saygrasp.core.errors import SaygraspError

    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    subprocess.run([sys.executable, "-m", "saygrasp", "scene", "render", str(DEMO), "--out", str(tmp_path / "frame")],
                   check=True, capture_output=True, env=env)
    session = Session(frame=tmp_path / "frame")
    try:
        q0 = session.driver.joint_positions().copy()
        planned = session.turn("pick up the red apple left of the mug")
        assert planned.status == "success" and "dry run" in planned.reason, planned
        assert planned.target["position"][1] < 0 and planned.holding is None
        assert np.allclose(session.driver.joint_positions(), q0)  # the dry-run arm never moved
        (tmp_path / "frame" / "rgb.png").write_bytes(b"not a png")  # the next turn reads the folder again
        broken = session.turn("pick up the banana")
        assert broken.status in ("refused", "failed") and "rgb.png" in broken.reason, broken
    finally:
        session.close()
    with pytest.raises(SaygraspError, match="--frame"):
        Session(DEMO, host="10.0.0.2")


def test_mandarin_answers_and_follow_ups():
    """The dialogue and the follow-ups read Mandarin as they read English (the parser's own readings)."""
    from saygrasp.app.followup import Recent, follow_up, name_it, says_it
    from saygrasp.language.parse import parse
    from saygrasp.objects.library import ObjectLibrary

    library = ObjectLibrary.builtin()
    pending = parse("把红色的苹果拿起来", library)
    dialogue = Dialogue()
    dialogue.ask(pending, "哪一个？", [Candidate(3, np.array([0.5, -0.15, 0.05])), Candidate(2, np.array([0.5, 0.16, 0.05]))])
    left = dialogue.read("左边的那个", parse("左边的那个", library))
    assert left.answer and left.command.target.colours == ("red",) and left.command.selector.superlative == "leftmost"
    other = dialogue.read("另一个", parse("另一个", library))
    assert other.command.selector.superlative == "rightmost"
    assert dialogue.read("取消", parse("取消", library)).kind == "cancel"

    recent = Recent(parse("把苹果放进碗里", library), "apple")
    banana = follow_up(parse("香蕉呢", library), recent)  # no verb: put the banana in the bowl too
    assert banana.action == "place" and banana.target.object_names == ("banana",)
    assert banana.destination == recent.command.destination
    assert follow_up(parse("拿起香蕉", library), recent).action == "pick"  # a verb said is kept
    assert says_it("把它放在盘子上") and "苹果" in name_it("把它放在盘子上", "apple", library)
    english = follow_up(parse("and the green one", library), Recent(parse("pick up the red apple", library), "apple"))
    assert english.target.head == "apple" and english.target.colours == ("green",)
    assert follow_up(parse("hello there", library), recent).status == "rejected"  # never made into a command


def test_end_pointing_waits_for_quiet_after_speech():
    """Push-to-talk ends on its own once the speaker has been quiet for END_SILENCE_S after speaking."""
    from saygrasp.speech.microphone import END_SILENCE_S, Microphone, utterance_ended
    from saygrasp.core.errors import AudioError

    rate = 16_000
    rng = np.random.default_rng(0)
    t = np.arange(int(1.2 * rate)) / rate
    # a voiced stretch: a 180 Hz buzz with harmonics, syllable-like amplitude
    voice = (0.3 * np.sin(2 * np.pi * 4 * t) ** 2 * (np.sin(2 * np.pi * 180 * t) + 0.5 * np.sin(2 * np.pi * 360 * t)))
    quiet = lambda s: 0.002 * rng.standard_normal(int(s * rate))  # noqa: E731 - room noise
    lead = quiet(0.3)
    assert not utterance_ended(np.concatenate([lead, voice]).astype(np.float32), rate)  # still speaking
    short = np.concatenate([lead, voice, quiet(END_SILENCE_S / 2)]).astype(np.float32)
    assert not utterance_ended(short, rate)  # a pause inside the command
    done = np.concatenate([lead, voice, quiet(END_SILENCE_S + 0.2)]).astype(np.float32)
    assert utterance_ended(done, rate)
    assert not utterance_ended(quiet(3.0).astype(np.float32), rate)  # nothing said: keep listening
    try:  # no sounddevice (or no device) here: a clear message, not a traceback
        Microphone().open()
    except AudioError as err:
        assert "microphone" in str(err) and "typed commands" in err.fix


def test_stable_poses_are_cached_by_mesh_content(tmp_path, monkeypatch):
    """The template build's stable poses come back the same from the cache, keyed by the mesh."""
    import trimesh

    from saygrasp.perception.templates import stable_poses

    monkeypatch.setenv("SAYGRASP_CACHE", str(tmp_path))
    box = trimesh.creation.box((0.04, 0.06, 0.1))
    first = stable_poses(box)
    assert len(list((tmp_path / "stable_poses").iterdir())) == 1
    again = stable_poses(box)
    assert np.allclose(first[0], again[0]) and np.allclose(first[1], again[1])
    stretched = trimesh.creation.box((0.04, 0.06, 0.2))
    stable_poses(stretched)  # another mesh, another entry
    assert len(list((tmp_path / "stable_poses").iterdir())) == 2
    for entry in (tmp_path / "stable_poses").iterdir():
        entry.write_bytes(b"damaged")  # a broken entry is computed again, not trusted
    recomputed = stable_poses(box)
    assert np.allclose(recomputed[0], first[0]) and np.allclose(recomputed[1], first[1])


def test_a_stop_read_before_the_turn_begins_holds_for_it():
    """'stop' read while the turn is taken but the engine thread has not begun it (it is busy): the
    turn starts halted instead of resuming the arm."""
    from concurrent.futures import ThreadPoolExecutor

    from saygrasp.cli.session import _run_turn

    class SeesTheStop(FakeSession):
        def turn(self, utterance, on_event=None, resume=True):
            self.stopped_at_start = self.stopped
            return super().turn(utterance, resume=resume)

    session, busy, blocker = SeesTheStop(), threading.Event(), threading.Event()
    engine = ThreadPoolExecutor(max_workers=1)
    engine.submit(blocker.wait, 10)  # the engine thread is still busy when the turn is taken
    runner = ThreadPoolExecutor(max_workers=1).submit(_run_turn, engine, session, "pick up the can", busy)
    assert busy.wait(10)
    session.stop()  # what the stdin reader does on "stop" while busy
    blocker.set()
    runner.result(timeout=10)
    assert session.stopped_at_start and session.stopped
    engine.shutdown()


def test_the_microphone_says_when_the_voice_begins():
    """record(on_voice=...) calls back once, after the speech starts and before the capture ends: the
    session begins looking at the table then (listen while looking)."""
    from saygrasp.speech.microphone import CHUNK_S, Microphone, voice_began

    rate = 16_000
    rng = np.random.default_rng(1)
    t = np.arange(int(1.5 * rate)) / rate
    voice = 0.3 * np.sin(2 * np.pi * 4 * t) ** 2 * (np.sin(2 * np.pi * 180 * t) + 0.5 * np.sin(2 * np.pi * 360 * t))
    capture = np.concatenate([0.002 * rng.standard_normal(int(0.6 * rate)), voice,
                              0.002 * rng.standard_normal(int(1.5 * rate))]).astype(np.float32)
    assert not voice_began(capture[: int(0.6 * rate)], rate) and voice_began(capture, rate)
    read_at: list[int] = []
    calls: list[int] = []
    mic = Microphone(_sd=played_device(capture, read_at))
    audio = mic.record(on_voice=lambda: calls.append(read_at[-1]))
    assert len(calls) == 1  # once
    began = calls[0] / rate
    assert 0.6 + 0.3 <= began <= 0.6 + 0.3 + 4 * CHUNK_S  # soon after the voice, not at the end
    assert read_at[-1] / rate > 0.6 + 1.5  # the capture went on until the speaker was quiet
    assert audio.sample_rate == rate
