"""The explorer served by Voila (as `make explore` serves it) and driven in Debian's chromium by
playwright: moving the theta_2 slider with the keyboard redraws the page with flexarm's numbers,
the play control animates the mode, no JavaScript error occurs, and the server stops cleanly
on Ctrl-C (SIGINT).

Skipped with a reason where chromium, Voila or playwright is missing; `.ci/run` requires them.
Playwright is imported inside the test so that collecting tests/ stays fast.
"""

from __future__ import annotations

import importlib.util
import os
import signal
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

import pytest

import flexarm as fa

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "notebooks" / "00_explore.ipynb"
CHROMIUM = Path("/usr/bin/chromium")
VOILA = Path(sys.executable).with_name("voila")
PRESSES = 5  # theta2 from -15 to +10 deg in 5-deg steps

pytestmark = [
    pytest.mark.skipif(not CHROMIUM.exists(), reason="needs Debian's chromium (apt chromium)"),
    pytest.mark.skipif(not VOILA.exists(), reason="needs voila in the venv (environment.txt)"),
    pytest.mark.skipif(
        importlib.util.find_spec("playwright") is None,
        reason="needs playwright in the venv (environment.txt)",
    ),
]

# Resolves when the status line changes, one animation frame later (the redraw painted): the
# milliseconds since the next keydown.
WATCH = """() => { window.__redrawn = new Promise(resolve => {
  let t0 = null;
  document.addEventListener('keydown', () => { t0 = performance.now(); },
                            {once: true, capture: true});
  const status = document.querySelector('.flexarm-status');
  new MutationObserver((_, observer) => {
    observer.disconnect();
    requestAnimationFrame(() => resolve(performance.now() - t0));
  }).observe(status, {subtree: true, childList: true, characterData: true});
}); }"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_listening(port: int, server: subprocess.Popen, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if server.poll() is not None:
            raise AssertionError(f"voila exited with {server.returncode} before listening")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise AssertionError(f"voila did not listen on port {port} within {timeout:.0f} s")


@pytest.fixture
def server(tmp_path):
    """Voila serving the explorer on a free port, as `make explore` does; stopped by SIGINT."""
    port = free_port()
    log = (tmp_path / "voila.log").open("w")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    proc = subprocess.Popen(
        [str(VOILA), "--no-browser", f"--port={port}", "--Voila.ip=127.0.0.1",
         "--Voila.port_retries=0", "--strip_sources=True", str(NOTEBOOK)],
        cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
    )  # fmt: skip
    try:
        wait_listening(port, proc)
        yield port, proc
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        log.close()


def readout(page, label: str) -> float:
    """The value a slider shows beside its label (d3 writes a Unicode minus)."""
    text = page.locator(".widget-slider", has_text=label).locator(".widget-readout").inner_text()
    return float(text.strip().replace("\u2212", "-"))


def test_slider_redraws_with_flexarms_numbers(server, record_property):
    from playwright.sync_api import sync_playwright

    port, proc = server
    errors: list[str] = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), headless=True)
        page = browser.new_page(viewport={"width": 1300, "height": 1100})
        # Voila's template links Font Awesome on a CDN (its bundle has the fonts too): answer
        # off-site requests with an empty stylesheet so the test does not need the network.
        page.route(
            lambda url: not url.startswith(f"http://127.0.0.1:{port}"),
            lambda route: route.fulfill(status=200, content_type="text/css", body=""),
        )
        page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.goto(f"http://127.0.0.1:{port}/", wait_until="domcontentloaded")
        page.wait_for_selector(".flexarm-status .omega1", timeout=90_000)
        code = page.locator(".jp-CodeCell .jp-InputArea, .cm-editor, .CodeMirror")
        assert page.locator(".jp-CodeCell").count() >= 4 and code.count() == 0, "code shown"
        assert (readout(page, "θ1 (deg)"), readout(page, "θ2 (deg)")) == (45.0, -15.0)

        handle = page.locator(".widget-slider", has_text="θ2 (deg)").locator(".noUi-handle")
        handle.focus()
        latency = []
        for _ in range(PRESSES):
            page.evaluate(WATCH)
            page.keyboard.press("ArrowRight")
            latency.append(page.evaluate("() => window.__redrawn"))
        # the last redraw is the last value the kernel sent: wait until the page shows it
        page.wait_for_function(
            "t => document.querySelector('.flexarm-status').innerText.includes(t)",
            arg=f"θ2 = {-15 + 5 * PRESSES:g}°",
        )
        theta1, theta2 = readout(page, "θ1 (deg)"), readout(page, "θ2 (deg)")
        shown = float(page.locator(".flexarm-frequencies td.omega").first.inner_text())
        status = page.locator(".flexarm-status").inner_text()
        image = page.locator(".widget-image").get_attribute("src")
        # the play control animates the mode: the picture changes frame after frame
        page.locator(".widget-play button").first.click()
        frames = set()
        for _ in range(20):
            frames.add(page.locator(".widget-image").get_attribute("src"))
            page.wait_for_timeout(100)
        page.locator(".widget-play button").first.click()  # pause
        browser.close()

    assert theta2 == -15.0 + 5 * PRESSES, f"the keyboard moved θ2 to {theta2}"
    assert "21 nodes" in status and "clamped base" in status, status
    robot = fa.paper_manipulator(joint_angles_deg=(theta1, theta2))
    expected = round(float(fa.modal(robot, nodes=21, n_modes=6).omega[0]), 4)
    assert shown == expected, f"page shows ω1 = {shown}, flexarm gives {expected}"
    assert image and image.startswith("blob:"), "no figure drawn"
    assert len(frames) >= 4, f"play drew {len(frames)} distinct frames in 2 s"
    assert not errors, errors
    median = statistics.median(latency)
    record_property("redraw_median_ms", round(median, 1))
    print(f"keypress to redrawn page: median {median:.0f} ms over {PRESSES}: {latency}")

    proc.send_signal(signal.SIGINT)  # Ctrl-C, as in `make explore`
    assert proc.wait(timeout=30) == 0, "voila did not stop cleanly on SIGINT"
