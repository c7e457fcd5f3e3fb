"""`saygrasp parse`: JSON on stdout, exit 0 for ok, 1 for ambiguous / rejected, 2 for bad input."""

import json
import subprocess
import sys

from saygrasp.cli import main


def test_parse_cli_ok_and_rejected(capsys):
    assert main(["parse", "pick up the red apple left of the mug"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok" and out["target"]["object_names"][0] == "apple"
    assert out["relation"]["kind"] == "left_of" and out["relation"]["reference"]["object_names"][0] == "mug"
    assert main(["parse", "给我一个茶壶"]) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["status"] == "rejected"
    assert "茶壶" in captured.err


def test_parse_cli_bad_library_is_one_line_error(tmp_path):
    r = subprocess.run([sys.executable, "-m", "saygrasp", "parse", "pick up the apple", "--library", str(tmp_path / "nope")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    # A usage error, as for every subcommand's --library: argparse names the flag and the problem.
    assert "Traceback" not in r.stderr and "error: argument --library" in r.stderr and "does not exist" in r.stderr


def test_parse_cli_ambiguous_exits_1_with_the_question(capsys):
    assert main(["parse", "pick up the left one on the right"]) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["status"] == "ambiguous"
    assert "'left'" in captured.err and "'right'" in captured.err


def test_parse_cli_empty_text_is_bad_input(capsys):
    for text in ("", "   ", "\t\n"):
        assert main(["parse", text]) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and captured.err.startswith("error:")
