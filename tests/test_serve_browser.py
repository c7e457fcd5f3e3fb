"""saygrasp serve in a real browser: Debian's headless Chromium driven by Playwright.

The real server (``python -m saygrasp serve`` on the demo scene: two red apples either side of a
mug) is started as a subprocess; Chromium's fake microphone plays a recorded "pick up the red
apple" while the push-to-talk button is held. The page must show the transcript, ask which apple,
take the answer by a click on "the left one", show the outcome and the table after the grasp, and
a request without the token must be refused; a second tab opened mid-dialogue is sent the state and
watches the grasp. A second browser that denies the microphone must say
so and still take typed commands. Ctrl-C (SIGINT) ends the server with exit 130.

``SAYGRASP_SERVE_SCREENSHOT=docs/img/serve.png`` also writes the screenshot taken after the grasp
there (scripts/screenshot_serve.sh); a normal run writes it only under pytest's tmp_path.
"""

from __future__ import annotations

import os
import selectors
import signal
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf
from scipy.signal import resample_poly

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "src" / "saygrasp" / "assets" / "demo_scene.yaml"
RECORDING = ROOT / "tests" / "data" / "recordings" / "en-joe" / "a582b15e2428.opus"  # "pick up the red apple"
CHROMIUM = Path("/usr/bin/chromium")
if not CHROMIUM.exists() and not os.environ.get("CI"):  # scripts/setup.sh installs it (and CI runs that)
    pytest.skip("needs Debian's chromium at /usr/bin/chromium (apt-get install chromium)", allow_module_level=True)
from playwright import sync_api  # noqa: E402  (the dev extra; after the check above)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """(page URL with its token, the server process); ended with SIGINT, which must give 130."""
    log = tmp_path_factory.mktemp("serve") / "stderr.txt"
    env = {**os.environ, "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1"}
    with open(log, "w") as err:
        proc = subprocess.Popen([sys.executable, "-m", "saygrasp", "serve", "--scene", str(DEMO),
                                 "--port", str(_free_port()), "--pace", "0"],
                                stdout=subprocess.PIPE, stderr=err, text=True, env=env, cwd=ROOT)
    selector = selectors.DefaultSelector()
    selector.register(proc.stdout, selectors.EVENT_READ)
    ready = selector.select(timeout=120)  # the models load first
    url = proc.stdout.readline().strip() if ready else ""
    if not url.startswith("http://127.0.0.1:"):
        proc.kill()
        pytest.fail(f"no URL from saygrasp serve: {url!r}; stderr: {log.read_text()[-2000:]}")
    yield url, proc
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 130, log.read_text()[-2000:]


@pytest.fixture(scope="module")
def microphone_wav(tmp_path_factory) -> Path:
    """The recorded command as the 16-bit 48 kHz WAV Chromium's fake microphone plays, with a
    little silence either side (as a person pressing the button before speaking)."""
    samples, rate = sf.read(str(RECORDING), dtype="float32")
    samples = samples if samples.ndim == 1 else samples.mean(axis=1)
    audio = resample_poly(samples, 48000, rate).astype(np.float32)
    pad = np.zeros(int(0.4 * 48000), dtype=np.float32)
    path = tmp_path_factory.mktemp("mic") / "cmd.wav"
    sf.write(str(path), np.concatenate([pad, audio, pad]), 48000, subtype="PCM_16")
    return path


def _launch(playwright, *args: str):
    # Playwright drives the system's chromium; it never downloads a browser of its own.
    return playwright.chromium.launch(executable_path=str(CHROMIUM), args=["--enable-unsafe-swiftshader", *args])


def test_talk_answer_by_click_and_grasp_in_chromium(server, microphone_wav, tmp_path):
    url, _ = server
    base, token = url.split("/?token=")
    seconds = sf.info(str(microphone_wav)).duration
    with sync_api.sync_playwright() as p:
        browser = _launch(p, "--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream",
                          f"--use-file-for-fake-audio-capture={microphone_wav}%noloop")
        context = browser.new_context(viewport={"width": 1400, "height": 1000})
        # without the token nothing is served and nothing runs
        assert context.request.get(base + "/").status == 401
        assert context.request.get(base + "/?token=wrong").status == 401
        assert context.request.post(base + "/api/say", data={"text": "pick up the can"}).status == 401
        page = context.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda err: errors.append(str(err)))
        page.goto(url)
        expect = sync_api.expect
        expect(page.locator("#connection")).to_have_text("ready", timeout=15_000)
        expect(page.locator("#rgb")).to_have_attribute("src", _data_url("jpeg"))
        before = page.locator("#rgb").get_attribute("src")

        # push to talk: hold the button while the fake microphone plays the recording
        page.locator("#talk").hover()
        page.mouse.down()
        expect(page.locator("#talk")).to_have_class(_has("recording"))
        page.wait_for_timeout(int(1000 * seconds) + 300)
        page.mouse.up()
        expect(page.locator("#heard")).to_contain_text("red apple", timeout=30_000)
        expect(page.locator("#command")).to_contain_text("apple")
        question = page.locator("#question")
        expect(question).to_be_visible(timeout=30_000)
        expect(page.locator("#question-text")).to_contain_text("apple")
        expect(page.locator("#cloud canvas")).to_have_count(1)  # the 3D view is drawn

        # a second tab, opened now, is sent the state (the question) and then watches the same turn
        watcher = context.new_page()
        watcher.goto(url)
        expect(watcher.locator("#question-text")).to_contain_text("apple", timeout=15_000)

        # answer by click
        page.get_by_role("button", name="the left one").click()
        expect(page.locator("#outcome")).to_contain_text("success", timeout=45_000)
        expect(watcher.locator("#outcome")).to_contain_text("success")
        expect(watcher.locator("#history li")).to_have_count(2)
        expect(question).to_be_hidden()
        expect(page.locator("#history li")).to_have_count(2)
        assert page.locator("#rgb").get_attribute("src") != before  # the table after the grasp
        expect(page.locator("#mask")).to_be_visible()
        shot = tmp_path / "serve.png"
        page.screenshot(path=str(shot))
        assert shot.stat().st_size > 10_000
        if os.environ.get("SAYGRASP_SERVE_SCREENSHOT"):
            page.screenshot(path=os.environ["SAYGRASP_SERVE_SCREENSHOT"])
        assert errors == []
        browser.close()


def test_a_denied_microphone_is_said_and_typing_still_works(server):
    url, _ = server
    with sync_api.sync_playwright() as p:
        browser = _launch(p, "--use-fake-device-for-media-stream", "--deny-permission-prompts")
        page = browser.new_page()
        page.goto(url)
        expect = sync_api.expect
        expect(page.locator("#connection")).to_have_text("ready", timeout=15_000)
        page.locator("#talk").hover()
        page.mouse.down()
        page.mouse.up()
        expect(page.locator("#notice")).to_contain_text("denied the microphone", timeout=10_000)
        expect(page.locator("#notice")).to_contain_text("type the command")
        expect(page.locator("#talk")).to_be_disabled()
        page.locator("#text").fill("cancel")
        page.locator("#text").press("Enter")
        expect(page.locator("#outcome")).to_contain_text("nothing moved", timeout=20_000)
        browser.close()


def _data_url(kind: str):
    import re

    return re.compile(rf"^data:image/{kind};base64,")


def _has(name: str):
    import re

    return re.compile(rf"\b{name}\b")
