"""The safety contract end to end, through the real CLI (``saygrasp.cli.main``):

- no file the user owns changes (every folder is hashed before and after);
- the exit code follows docs/cli.md (0 done, 1 refused / asked / failed safely, 2 bad input,
  70 internal error, 130 interrupted) and the message is one line, never a traceback;
- the run record (``result.json``) says whether, and how, the arm moved, and never describes
  an earlier run.
"""

from __future__ import annotations

import hashlib
import json
import os
from importlib import resources
from pathlib import Path

import pytest

from saygrasp.cli import main

DEMO_SCENE = str(Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml"))))
EXPLICIT = "tabletop_explicit"  # red apple, white mug, green apple, blue toy block at explicit poses


def tree_hash(root: Path) -> dict[str, str]:
    """Every file under ``root`` (relative path -> sha256), links and empty folders included."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            path = Path(dirpath) / name
            rel = str(path.relative_to(root))
            if path.is_symlink():
                out[rel] = "link:" + os.readlink(path)
            elif path.is_file():
                out[rel] = hashlib.sha256(path.read_bytes()).hexdigest()
            else:
                out[rel] = "dir"
    return out


def user_folder(root: Path) -> Path:
    """A folder of the user's own: a text file, a hidden file, a sub-folder, and a file named like ours."""
    root.mkdir(parents=True, exist_ok=True)
    (root / "notes.txt").write_text("my notes\n")
    (root / ".hidden").write_text("x")
    (root / "sub").mkdir(exist_ok=True)
    (root / "sub" / "data.csv").write_text("a,b\n1,2\n")
    (root / "result.json").write_text('{"mine": true}\n')
    return root


def run_cli(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err and "Traceback" not in cap.out
    return code, cap.out, cap.err


def record_of(out: str) -> dict:
    """The result.json a run printed as ``result: PATH``."""
    line = next(l for l in out.splitlines() if l.startswith("result: "))
    return json.loads(Path(line.split("result: ", 1)[1]).read_text())


def without_new_run_folders(before: dict[str, str], after: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in after.items() if not k.split("/")[0].startswith("run-") or k in before}


# --------------------------------------------------------------------- nothing the user owns is lost


@pytest.mark.slow
def test_a_folder_of_user_files_is_left_alone_and_the_report_goes_into_a_new_run_folder(tmp_path, capsys):
    out = user_folder(tmp_path / "mine")
    before = tree_hash(out)
    code, stdout, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug", "--out", str(out))
    assert code == 0
    after = tree_hash(out)
    assert without_new_run_folders(before, after) == before  # every user file as it was
    runs = [p for p in out.iterdir() if p.name.startswith("run-")]
    assert len(runs) == 1 and (runs[0] / "report.html").is_file()
    assert "left alone" in stderr and str(runs[0]) in stderr
    record = record_of(stdout)
    assert record["status"] == "success" and record["motion"]["moved"]


@pytest.mark.slow
def test_out_dot_in_a_user_folder_leaves_no_hidden_files_beside_it(tmp_path, capsys, monkeypatch):
    home = user_folder(tmp_path / "home")
    parent_before = {p.name for p in tmp_path.iterdir()}
    before = tree_hash(home)
    monkeypatch.chdir(home)
    code, stdout, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the teapot", "--out", ".")
    assert code == 1  # refused: no teapot in the library
    assert without_new_run_folders(before, tree_hash(home)) == before
    assert {p.name for p in tmp_path.iterdir()} == parent_before  # nothing hidden left in the parent
    assert record_of(stdout)["status"] == "rejected" and not record_of(stdout)["motion"]["moved"]


def test_an_existing_file_as_out_is_refused_and_kept(tmp_path, capsys):
    target = tmp_path / "report"
    target.write_text("keep me\n")
    code, _, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug", "--out", str(target))
    assert code == 2 and "is a file" in stderr and stderr.count("\n") <= 2
    assert target.read_text() == "keep me\n" and sorted(p.name for p in tmp_path.iterdir()) == ["report"]


@pytest.mark.slow
def test_a_rerun_replaces_only_its_own_files_and_no_stale_report_remains(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug", "--out", str(out))
    assert code == 0 and (out / "motion.gif").is_file()
    (out / "my_notes.txt").write_text("added by the user\n")  # into a folder saygrasp made
    code, stdout, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the teapot", "--out", str(out))
    assert code == 1
    assert json.loads((out / "result.json").read_text())["status"] == "rejected"
    assert not (out / "motion.gif").exists()  # the earlier run's animation does not describe this one
    assert (out / "my_notes.txt").read_text() == "added by the user\n"
    assert not [p for p in out.iterdir() if p.name.startswith("run-")]  # our folder: used in place


def test_objects_show_never_overwrites_a_png_it_did_not_write(tmp_path, capsys):
    theirs = tmp_path / "photo.png"
    from PIL import Image

    Image.new("RGB", (4, 4), (1, 2, 3)).save(theirs)
    before = theirs.read_bytes()
    code, _, stderr = run_cli(capsys, "objects", "show", "mug", "--out", str(theirs))
    assert code == 2 and "did not write" in stderr and theirs.read_bytes() == before
    ours = tmp_path / "mug.png"
    assert run_cli(capsys, "objects", "show", "mug", "--out", str(ours))[0] == 0
    assert run_cli(capsys, "objects", "show", "mug", "--out", str(ours), "--colour", "red")[0] == 0  # ours: replaced


# --------------------------------------------------------------------- check before you move


class _MustNotRun(Exception):
    pass


@pytest.fixture
def no_motion(monkeypatch):
    """Fail the test if the arm is sent anything."""
    from saygrasp.robot.drivers.sim import SimDriver

    def refuse(self, *a, **k):
        raise _MustNotRun("the arm was moved")

    for name in ("move_joints", "open_gripper", "close_gripper"):
        monkeypatch.setattr(SimDriver, name, refuse)


def test_an_unwritable_out_fails_before_the_arm_moves(tmp_path, capsys, no_motion):
    # /proc refuses new folders even to root (CI runs as root, so chmod cannot make a read-only place).
    code, _, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug",
                              "--out", "/proc/saygrasp-test-out")
    assert code == 2 and "cannot create" in stderr


def test_bad_audio_is_refused_before_any_model_loads(tmp_path, capsys, monkeypatch, no_motion):
    from saygrasp.speech.recognizer import Recognizer

    def no_model(self):
        raise _MustNotRun("a model was loaded for a file that is not audio")

    monkeypatch.setattr(Recognizer, "_load", no_model)
    junk = tmp_path / "command.wav"
    junk.write_bytes(os.urandom(4000))
    code, _, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--audio", str(junk), "--out", str(tmp_path / "o"))
    assert code == 2 and "audio" in stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv, words", [
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--seed", "-1"], "--seed"),
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--seed", str(2**32)], "--seed"),
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--seed", "1.5"], "--seed"),
    (["run", "--scene", EXPLICIT, "--say", "   "], "empty"),
    (["run", "--scene", EXPLICIT, "--say", "pick up\x00 the mug"], "control"),
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--host", "10.0.0.2"], "--frame"),
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--camera", "nope"], "nope"),
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--library", "/nonexistent/objects"], "does not exist"),
    (["run", "--scene", EXPLICIT, "--say", "pick up the mug", "--model", "elsewhere"], "--model"),
    (["bench", "--suite", "smoke", "--rounds", "0"], "--rounds"),
    (["bench", "--suite", "smoke", "--rounds", "-1"], "--rounds"),
    (["bench", "--suite", "smoke", "--limit", "0"], "--limit"),
    (["bench", "--suite", "smoke", "--workers", "0"], "--workers"),
    (["bench", "--suite", "smoke", "--workers", "-1"], "--workers"),
    (["scene", "render", EXPLICIT, "--out", "x", "--seed", "-5"], "--seed"),
    (["perceive", EXPLICIT, "--say", "the mug", "--out", "x", "--seed", "-5"], "--seed"),
])
def test_bad_flags_are_usage_errors_that_run_nothing(argv, words, capsys, tmp_path, monkeypatch, no_motion):
    monkeypatch.chdir(tmp_path)
    code, _, stderr = run_cli(capsys, *argv)
    assert code == 2 and words in stderr
    assert not list(tmp_path.iterdir())  # no output folder was made


@pytest.mark.parametrize("text, flag", [pytest.param("pick up the mug", "zh", marks=pytest.mark.slow),
                                         pytest.param("拿起杯子", "en", marks=pytest.mark.slow)])  # ~9 s each
def test_a_declared_language_the_text_is_not_in_is_refused_not_overridden(text, flag, tmp_path, capsys, no_motion):
    code, stdout, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", text, "--language", flag,
                              "--out", str(tmp_path / "o"))
    assert code == 1
    record = record_of(stdout)
    assert record["status"] == "rejected" and "--language" in record["reason"] and not record["motion"]["moved"]
    assert run_cli(capsys, "parse", text, "--language", flag)[0] == 1


@pytest.mark.parametrize("body, words", [
    ("rounds: .nan", "rounds"), ("seed: -4", "seed"), ("speech: {snr_db: [.inf]}", "snr_db"),
    ("rounds: 0", "rounds"), ("a: &a [*a]", "alias"), ("rounds: '3'", "rounds"),
])
def test_a_suite_file_is_checked_like_a_scene_file(body, words, tmp_path, capsys, no_motion):
    suite = tmp_path / "suite.yaml"
    suite.write_text(f"name: mine\nprotocol: clutter\n{body}\n")
    code, _, stderr = run_cli(capsys, "bench", "--suite", str(suite), "--out", str(tmp_path / "b"))
    assert code == 2 and words in stderr and not (tmp_path / "b").exists()


def test_run_suite_validates_counts_when_called_as_a_library():
    from saygrasp.core.errors import SaygraspError
    from saygrasp.eval.bench import run_suite

    for kw in ({"rounds": 0}, {"limit": 0}, {"workers": 0}, {"rounds": -1}, {"workers": True}):
        with pytest.raises(SaygraspError):
            run_suite("smoke", **kw)


# --------------------------------------------------------------------- interrupted, crashed


@pytest.mark.slow
def test_ctrl_c_mid_motion_leaves_an_interrupted_record_of_what_moved(tmp_path, capsys, monkeypatch):
    from saygrasp.robot.drivers.sim import SimDriver

    out = tmp_path / "out"
    assert run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug", "--out", str(out))[0] == 0
    assert json.loads((out / "result.json").read_text())["status"] == "success"  # an earlier success ...

    real_move, calls = SimDriver.move_joints, []

    def interrupted_on_second_move(self, trajectory):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real_move(self, trajectory)

    monkeypatch.setattr(SimDriver, "move_joints", interrupted_on_second_move)
    code, _, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug", "--out", str(out))
    assert code == 130 and "interrupted" in stderr and "result.json" in stderr
    record = json.loads((out / "result.json").read_text())  # ... is not left looking like this run's
    assert record["status"] == "interrupted"
    motion = record["motion"]
    assert motion["moved"] and motion["interrupted_during"] == "move_joints"
    moves = [c for c in motion["commands"] if c["command"] == "move_joints"]
    assert len(moves) == 2 and "result" not in moves[1]  # the second never finished
    assert motion["commands"][-1]["command"] == "stop"
    assert not (out / "motion.gif").exists()


def test_an_internal_error_is_one_line_with_the_traceback_in_a_file(tmp_path, capsys, monkeypatch):
    import saygrasp.cli.parse as lc

    def broken(args):
        raise RuntimeError("simulated bug")

    parser_register = lc.register

    def register(subparsers):
        parser_register(subparsers)
        subparsers.choices["parse"].set_defaults(func=broken)

    monkeypatch.setattr(lc, "register", register)
    code, _, stderr = run_cli(capsys, "parse", "pick up the mug")
    assert code == 70 and "internal error" in stderr and "simulated bug" in stderr
    path = Path(stderr.split("the traceback is in ", 1)[1].split()[0].rstrip("."))
    assert "RuntimeError: simulated bug" in path.read_text()


@pytest.mark.slow
def test_speech_the_recogniser_doubts_is_asked_again_and_the_arm_does_not_move(tmp_path, capsys, no_motion):
    """English speech with --language zh: Whisper, forced into Mandarin, writes a guess (Latin letters or
    a made-up Mandarin sentence); its own detection hears English. The arm does not move, and the run
    says why: asked back at the speech stage naming --language, or refused naming what it could not use."""
    import subprocess

    wav = tmp_path / "cmd.wav"
    subprocess.run(["espeak-ng", "-v", "en-us", "-w", str(tmp_path / "raw.wav"), "pick up the mug"], check=True)
    subprocess.run(["sox", str(tmp_path / "raw.wav"), "-r", "16000", str(wav)], check=True)
    code, stdout, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--audio", str(wav), "--language", "zh",
                              "--out", str(tmp_path / "o"))
    assert code == 1
    record = record_of(stdout)
    assert not record["motion"]["moved"]
    assert record["status"] in ("ambiguous", "rejected")
    if record["status"] == "ambiguous" and record["stage"] == "speech":
        assert "--language" in record["question"]
    else:  # the guess was read as Mandarin and could not be used: the refusal says so
        assert record["reason"]


@pytest.mark.slow
def test_when_the_report_cannot_be_written_after_the_arm_moved_the_record_goes_to_a_named_fallback(
        tmp_path, capsys, monkeypatch):
    import shutil

    from saygrasp.robot.drivers.sim import SimDriver

    out = tmp_path / "out"
    real_close = SimDriver.close_gripper

    def close_and_lose_the_folder(self, force):
        shutil.rmtree(out)  # the output folder disappears (and a file takes its place) while the arm works
        out.write_text("not a folder any more\n")
        return real_close(self, force)

    monkeypatch.setattr(SimDriver, "close_gripper", close_and_lose_the_folder)
    code, stdout, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--say", "pick up the mug", "--out", str(out))
    assert code == 0  # the grasp itself succeeded
    assert "could not be written" in stderr
    record = record_of(stdout)  # printed as the fallback's path
    assert record["status"] == "success" and record["motion"]["moved"]
    assert out.read_text() == "not a folder any more\n"


@pytest.mark.slow
def test_telephone_band_speech_is_confirmed_never_acted_on(tmp_path, capsys, no_motion):
    """At 8 kHz Whisper reads colours wrong with high confidence ("green" -> "red"), so a telephone-band
    recording is asked back, naming what was heard, however sure the recogniser is."""
    import subprocess

    raw, narrow, wav = tmp_path / "raw.wav", tmp_path / "narrow.wav", tmp_path / "cmd.wav"
    subprocess.run(["espeak-ng", "-v", "en-us", "-w", str(raw), "pick up the green apple"], check=True)
    subprocess.run(["sox", str(raw), "-r", "8000", str(narrow)], check=True)
    subprocess.run(["sox", str(narrow), "-r", "16000", str(wav)], check=True)
    code, stdout, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--audio", str(wav), "--out", str(tmp_path / "o"))
    assert code == 1
    record = record_of(stdout)
    assert record["status"] == "ambiguous" and record["stage"] == "speech" and not record["motion"]["moved"]
    assert "telephone" in record["question"] and record["transcript"] in record["question"]


def test_no_microphone_is_one_line_and_leaves_no_folder(tmp_path, capsys, monkeypatch, no_motion):
    from saygrasp.core.errors import AudioError
    import saygrasp.speech.audio as audio_module

    def no_device(seconds, *a, **k):
        raise AudioError("no microphone found", "plug one in, or record a WAV file and pass its path")

    monkeypatch.setattr(audio_module, "record", no_device)
    code, _, stderr = run_cli(capsys, "run", "--scene", EXPLICIT, "--mic", "--out", str(tmp_path / "o"))
    assert code == 2 and "microphone" in stderr and not (tmp_path / "o").exists()


@pytest.mark.slow
def test_a_microphone_command_keeps_its_recording_in_the_run_folder(tmp_path, capsys, monkeypatch):
    import subprocess

    import saygrasp.speech.audio as audio_module

    raw, wav = tmp_path / "raw.wav", tmp_path / "said.wav"
    subprocess.run(["espeak-ng", "-v", "en-us", "-w", str(raw), "pick up the mug"], check=True)
    subprocess.run(["sox", str(raw), "-r", "16000", str(wav)], check=True)
    monkeypatch.setattr(audio_module, "record", lambda seconds, *a, **k: audio_module.load_audio(wav))
    out = tmp_path / "o"
    code, stdout, _ = run_cli(capsys, "run", "--scene", EXPLICIT, "--mic", "--out", str(out))
    # docs/cli.md: 0 when the object was lifted; espeak's "pick up the mug" is heard as said.
    assert code == 0 and (out / "mic.wav").is_file()
    record = record_of(stdout)
    assert record["status"] == "success" and record["command"]["target"]["object_names"] == ["mug"], record["reason"]
    assert audio_module.load_audio(out / "mic.wav").duration > 0.5
    assert "mic.wav" in json.loads((out / ".saygrasp-outputs.json").read_text())["files"]
