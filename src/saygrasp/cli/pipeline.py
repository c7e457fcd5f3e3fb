"""``saygrasp demo``, ``saygrasp run`` and ``saygrasp bench``: the product's front door."""

from __future__ import annotations

import argparse
import io
import logging
import sys
from importlib import resources
from pathlib import Path

import soundfile as sf

from saygrasp.app.frame_run import run_frame
from saygrasp.app.outputs import OutputFolder
from saygrasp.app.results import PipelineResult, Status
from saygrasp.app.sim_run import run_episode
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.errors import SaygraspError
from saygrasp.core.io import atomic_write_bytes
from saygrasp.eval.bench import RESULTS, run_suite
from saygrasp.eval.episode import GroundTruthJudge
from saygrasp.eval.suites import load_suite
from saygrasp.eval.unseen import held_out_suite
from saygrasp.speech import audio as speech_audio
from saygrasp.speech.audio import Audio

log = logging.getLogger(__name__)

DEMO_SAY = "pick up the red apple left of the mug"  # what the bundled recording says
MIC_SECONDS = 5.0  # `run --mic`: one command's worth of speech


def _asset(name: str) -> Path:
    return Path(str(resources.files("saygrasp.assets").joinpath(name)))


def register(subparsers: argparse._SubParsersAction) -> None:
    demo = subparsers.add_parser("demo", help=help_of("demo"))
    demo.add_argument("--out", type=Path, default=Path("out/demo"), help="report folder (default out/demo)")
    demo.add_argument("--robot", choices=("panda", "ur5e"), default="panda")
    demo.add_argument("--text", action="store_true", help="use the command as text instead of the bundled recording")
    demo.set_defaults(func=_cmd_demo)

    run = subparsers.add_parser("run", help=help_of("run"))
    where = run.add_mutually_exclusive_group(required=True)
    where.add_argument("--scene", type=Path, help="scene YAML, simulated (see docs/scene_format.md)")
    where.add_argument("--frame", type=Path,
                       help="frame folder from a real camera: rgb.png, depth.npy or depth.png, camera.json "
                            "(docs/frame_format.md); a dry run unless --host is given")
    source = run.add_mutually_exclusive_group(required=True)
    source.add_argument("--say", type=cli_types.text_argument, help="the command as text")
    source.add_argument("--audio", type=cli_types.existing_file, help="the command as a WAV/FLAC/OGG recording")
    source.add_argument("--mic", action="store_true", help="record the command from the microphone")
    run.add_argument("--robot", choices=("panda", "ur5e"), help="override the scene's robot")
    run.add_argument("--camera", help="camera name (default: the scene's first camera)")
    run.add_argument("--host", help="with --frame: the real arm's address (panda-python / ur-rtde); "
                                    "without it nothing moves and the commands go to commands.json")
    run.add_argument("--out", type=Path, default=Path("out/run"),
                     help="report folder (default out/run); a folder holding files saygrasp did not write "
                          "is left alone and the report goes into a new run-<time> folder inside it")
    cli_types.add_library_option(run)
    run.add_argument("--model", help="Whisper model folder or name (default: the packaged base model)")
    run.add_argument("--language", choices=("en", "zh"), help="the command's language (default: detect it)")
    run.add_argument("--strategy", choices=("full", "wsgs_box"), default="full", help="grasp strategy")
    run.add_argument("--no-moving-others", dest="move_others", action="store_false",
                     help="never move an object the command did not name: refuse when others are in the way "
                          "(default: set them aside or push them first, saying so; docs/clear_the_way.md)")
    run.add_argument("--slide-flat", action=argparse.BooleanOptionalAction, default=True,
                     help="slide a target lying flat (a book, a plate) over a seen table edge and take it there "
                          "(default: on; --no-slide-flat refuses it instead; docs/clear_the_way.md)")
    run.add_argument("--seed", type=cli_types.seed, default=None,
                     help="placement seed (default: the scene's placement.seed, as `scene render` uses)")
    run.set_defaults(func=_cmd_run)

    bench = subparsers.add_parser("bench", help=help_of("bench"))
    bench.add_argument("--suite", required=True, help="suite YAML, or a built-in suite name (e.g. wsgs_table)")
    bench.add_argument("--robot", choices=("panda", "ur5e"), help="override the suite's robot")
    bench.add_argument("--workers", type=cli_types.bounded_int(1, 64),
                       help="episodes in parallel, 1 to 64: local processes (default 1), or with --ray "
                            "and no address the local Ray's CPUs (default all)")
    bench.add_argument("--ray", nargs="?", const="local", metavar="ADDRESS",
                       help="run the episodes as Ray tasks: on a local Ray, or on the cluster at ADDRESS "
                            "(HOST:PORT of its head, e.g. 10.0.0.5:6379); docs/ray.md")
    bench.add_argument("--resume", action="store_true",
                       help="go on from the --out folder's episodes.jsonl: run only the episodes not in it")
    bench.add_argument("--rounds", type=cli_types.positive_int,
                       help="clutter suites: rounds, 1 or more (100 for the full protocol)")
    bench.add_argument("--limit", type=cli_types.positive_int, help="run only the first N episodes (N >= 1)")
    bench.add_argument("--out", type=Path, default=Path("out/bench"), help="report folder")
    bench.add_argument("--depth-noise", choices=("none", "d435", "azure_kinect"),
                       help="give every episode's camera a real camera's depth errors (default: the suite's)")
    bench.add_argument("--lighting", choices=("fixed", "varied"),
                       help="the scene lights: the default ones, or drawn per episode around them (sim/lighting.py; "
                            "default: the suite's)")
    bench.add_argument("--held-out", action="store_true",
                       help="generated-object suites: draw the objects from the reserved test seeds "
                            "(objects/unseen.py TEST_SEEDS, the final check) instead of the development ones")
    bench.add_argument("--voices", nargs="+", metavar="VOICE",
                       help="speech episodes' voices: espeak-ng voice names, or folders of recordings whose "
                            "manifest.yaml maps each command to a file (e.g. tests/data/recordings/en-joe)")
    bench.add_argument("--slide-flat", action=argparse.BooleanOptionalAction, default=None,
                       help="slide a target lying flat over a seen table edge and take it there, or not "
                            "(default: the suite's slide_flat, on unless it says otherwise; docs/clear_the_way.md)")
    bench.set_defaults(func=_cmd_bench)


def _cmd_demo(args: argparse.Namespace) -> int:
    audio = None if args.text else _asset("demo_command.wav")
    # The simulator knows which apple is meant: the report shows whether that one was lifted.
    result = run_episode(_asset("demo_scene.yaml"), out_dir=args.out, say=DEMO_SAY if args.text else None,
                         audio=audio, robot=args.robot, title="saygrasp demo",
                         judge=GroundTruthJudge("red_apple_left"))
    assert result.out is not None  # a run with an output folder reports into it
    _say_where(result.out)
    print(f"{result.status}: {result.reason}")
    print(f"report: {result.out.path / 'report.html'}")
    return exit_code(result.status)


def _cmd_run(args: argparse.Namespace) -> int:
    if args.host and args.frame is None:
        raise SaygraspError("--host only works with --frame", "drop --host, or give a recorded frame with --frame")
    if args.model is not None and args.say is not None:
        raise SaygraspError("--model chooses the speech recogniser, and --say gives the command as text",
                            "drop --model, or speak the command with --audio or --mic")
    if args.frame is not None and (args.seed is not None or args.camera is not None):
        flag = "--seed" if args.seed is not None else "--camera"
        raise SaygraspError(f"{flag} only works with --scene", f"drop {flag}: a recorded frame has one camera and layout")
    audio = args.audio
    if args.mic:  # recorded (and checked) in memory: no microphone, no folder left behind
        OutputFolder.check(args.out)
        audio = speech_audio.record(MIC_SECONDS)  # through the module: tests stand a recording in for it
    if args.frame is not None:
        return _run_frame(args, audio, args.out)
    result = run_episode(args.scene, out_dir=args.out, say=args.say, audio=audio, robot=args.robot,
                         camera=args.camera, extra_libraries=args.library, whisper_model=args.model,
                         grasp_strategy=args.strategy, seed=args.seed, language=args.language,
                         judge=GroundTruthJudge(), move_others=args.move_others, slide_flat=args.slide_flat,
                         announce=lambda message: print(f"robot: {message}", flush=True))
    _keep_recording(result, audio if args.mic else None)
    _print_result(result)
    return exit_code(result.status)


def _keep_recording(result: PipelineResult, audio: Audio | None) -> None:
    """The microphone recording is part of the run's record: ``mic.wav`` beside ``result.json``."""
    if audio is None or result.out is None:
        return
    buf = io.BytesIO()
    sf.write(buf, audio.samples, audio.sample_rate, format="WAV", subtype="PCM_16")
    atomic_write_bytes(result.out.file("mic.wav"), buf.getvalue())


def _run_frame(args: argparse.Namespace, audio: Path | Audio | None, out: Path) -> int:
    result = run_frame(args.frame, out, say=args.say, audio=audio, robot=args.robot, host=args.host,
                       extra_libraries=args.library, whisper_model=args.model, grasp_strategy=args.strategy,
                       language=args.language)
    _keep_recording(result, audio if args.mic else None)
    _print_result(result)
    if result.status == "planned" and result.out is not None:
        print(f"commands a robot would receive: {result.out.path / 'commands.json'}")
    return exit_code(result.status)


def exit_code(status: Status) -> int:
    """The exit-code contract (docs/cli.md): 0 done (a dry run's plan is its result), 1 refused,
    asked back or failed safely."""
    return 0 if status in ("success", "planned") else 1


def _say_where(out: OutputFolder) -> None:
    if out.redirected:
        print(f"note: {out.note()}", file=sys.stderr)


def _print_result(result: PipelineResult) -> None:
    out, record = result.out, result.record_path
    assert out is not None and record is not None  # set by the run that wrote the report
    _say_where(out)
    print(f"{result.status} at {result.stage}: {result.reason}")
    if len(result.actions) > 1:  # more than the grasp of the target: say what was done first
        print("actions: " + "; ".join(a.sentence() for a in result.actions))
    if result.question:
        print(f"question: {result.question}")
    if Path(record).parent != out.path:
        print(f"warning: the report could not be written to {out.path}; the record of this run is {record}",
              file=sys.stderr)
    print(f"result: {record}")


def _cmd_bench(args: argparse.Namespace) -> int:
    suite, _ = load_suite(args.suite)  # a bad suite file fails before the output folder is made
    if args.held_out:
        held_out_suite(suite)  # so does --held-out on a suite with no generated objects
    if args.resume and not (args.out / RESULTS).is_file():  # checked before a fresh folder is made
        raise SaygraspError(f"--resume: {args.out} holds no {RESULTS} of an earlier run",
                            "give --out the folder the interrupted run reported into (its report: line), "
                            "or drop --resume")
    out = OutputFolder.open(args.out, "bench")
    _say_where(out)
    report = run_suite(args.suite, robot=args.robot, workers=args.workers, rounds=args.rounds,
                       limit=args.limit, out_dir=out, depth_noise=args.depth_noise, lighting=args.lighting,
                       voices=args.voices, ray=args.ray, resume=args.resume, slide_flat=args.slide_flat,
                       held_out=args.held_out)
    print(report.markdown)
    print(f"report: {out.path / 'report.md'}")
    return 0
