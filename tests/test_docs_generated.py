"""The docs stay reference: docs/benchmarks.md is generated from benchmarks/history/, docs/architecture.md
stays short, and every relative link in the docs points to a file that exists."""
from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = sorted((ROOT / "docs").glob("*.md")) + sorted((ROOT / "docs" / "decisions").glob("*.md")) + \
    sorted((ROOT / "docs" / "benchmarks").glob("*.md")) + [ROOT / "README.md"]
MD_LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
DOC_PATH = re.compile(r"`(docs/[\w./-]+\.md)`")


def _report_module():
    spec = importlib.util.spec_from_file_location("bench_report", ROOT / "benchmarks" / "report.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while the file runs
    spec.loader.exec_module(module)
    return module


def test_benchmarks_doc_matches_the_history():
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "report.py"), "--check"],
                          capture_output=True, text=True, cwd=ROOT, check=False)
    assert done.returncode == 0, done.stderr or done.stdout


def test_check_fails_on_a_stale_page(tmp_path):
    report = _report_module()
    stale = tmp_path / "benchmarks.md"
    stale.write_text(report.render(report.load_history()) + "| a hand-edited row |\n")
    report.DOC = stale
    assert report.main(["--check"]) == 1
    report.main([])
    assert report.main(["--check"]) == 0


def test_each_suite_has_its_page_and_the_index_links_it_and_stays_short():
    report = _report_module()
    suites = report.load_history()
    index = report.render(suites)
    for suite in suites:
        assert f"(benchmarks/{suite.sid}.md)" in index
        assert (ROOT / "docs" / "benchmarks" / f"{suite.sid}.md").is_file()
        for name in report.headline(suite):  # the index shows the headline rows, the page every row
            assert f"| {name} |" in index
    assert len(index.encode()) <= 32 * 1024  # the hook's aim is 30 kB: the detail lives on the suites' pages


def test_a_suite_may_show_fewer_columns_on_the_index_than_on_its_page():
    report = _report_module()
    suite = next(s for s in report.load_history() if s.index_variants)
    hidden = sorted({r.variant for r in suite.runs} - set(suite.index_variants))
    assert hidden  # e.g. the generated-object suites' "lighting fixed" columns
    entry, page = "\n".join(report.render_entry(suite)), report.render_page(suite)
    head = next(line for line in entry.splitlines() if line.startswith("| metric |"))
    columns = {cell.strip() for cell in head.strip().strip("|").split("|")}  # "Panda" is in "Panda, realistic"
    assert not columns & set(hidden) and set(suite.index_variants) <= columns
    assert all(v in page for v in hidden)


def test_only_pages_the_script_wrote_are_removed(tmp_path):
    report = _report_module()
    report.DOC = tmp_path / "benchmarks.md"
    assert report.main([]) == 0
    pages = tmp_path / "benchmarks"
    gone = pages / "a_suite_since_removed.md"
    gone.write_text(f"# Old\n\n{report.MARKER}\n")
    mine = pages / "notes_by_hand.md"
    mine.write_text("# My notes\n")
    assert report.main(["--check"]) == 1  # a page of no suite is stale
    assert report.main([]) == 0
    assert not gone.exists() and mine.read_text() == "# My notes\n"
    assert report.main(["--check"]) == 0


def test_every_run_says_where_it_came_from():
    report = _report_module()
    suites = report.load_history()
    assert {"wsgs_table", "seed2_table", "speech_noise", "clutter_packed", "clutter_pile", "perception",
            "speech_recorded", "language"} <= {s.sid for s in suites}
    for suite in suites:
        assert suite.runs, suite.sid
        assert suite.rerun, suite.sid
        for run in suite.runs:
            assert re.fullmatch(r"\d{4}-\d\d-\d\d(T\d\d:\d\d)?", run.date), run.path
            assert run.cpu and run.command and run.metrics, run.path
            assert run.commit is None or re.fullmatch(r"[0-9a-f]{7,40}", run.commit), run.path


def test_the_page_shows_the_latest_run_of_each_column():
    report = _report_module()
    wsgs = next(s for s in report.load_history() if s.sid == "wsgs_table")
    text = "\n".join(report.render_suite(wsgs))
    newest = max((r for r in wsgs.runs if r.variant == "Panda"), key=lambda r: r.date)
    assert f"`{newest.commit}`" in text.split("| commit |")[1].split("\n")[0]


def test_architecture_doc_is_at_most_15_kb():
    size = (ROOT / "docs" / "architecture.md").stat().st_size
    assert size <= 15_000, f"docs/architecture.md is {size} bytes; move detail to docs/decisions/"


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_point_to_files(doc):
    text = doc.read_text(encoding="utf-8")
    broken = []
    for target in MD_LINK.findall(text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        path = target.split("#", 1)[0]
        if not (doc.parent / path).exists():
            broken.append(target)
    for path in DOC_PATH.findall(text):
        if not (ROOT / path).exists():
            broken.append(path)
    assert not broken, f"{doc.relative_to(ROOT)} links to missing files: {broken}"


def test_a_bench_report_is_stored_as_a_run(tmp_path):
    report = _report_module()
    (tmp_path / "wsgs_table").mkdir()
    (tmp_path / "wsgs_table" / "suite.json").write_text(
        '{"title": "wsgs", "order": 1, "about": "x", "rerun": ["saygrasp bench --suite wsgs_table"]}')
    bench = tmp_path / "report.json"
    bench.write_text('{"suite": "wsgs_table", "robot": "panda", "metrics": [["S-AOI (%)", 95.0, 91.7]], "records": []}')
    report.HISTORY = tmp_path
    path = report.add_bench_report(bench, "Panda", "saygrasp bench --suite wsgs_table", "abc1234", "test CPU",
                                   "2027-01-01T10:00", None)
    (suite,) = report.load_history(tmp_path)
    (run,) = suite.runs
    assert run.path == path and run.commit == "abc1234" and run.value("S-AOI (%)") == (True, 95.0, 91.7)
    assert "| S-AOI (%) | 95 | 91.7 |" in "\n".join(report.render_suite(suite))
