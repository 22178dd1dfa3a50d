"""The explorer served by Voila (as `make explore` serves it) and driven in Debian's chromium by
playwright: moving the theta_2 slider with the keyboard redraws the page with flexarm's numbers,
the play control animates the mode, the scale control, the pinned base's rigid-mode label, the
reset button and the motion tab (shapers, residual) work, no JavaScript error occurs, and the
server stops cleanly on Ctrl-C (SIGINT).

Timings (first paint, keypress to redrawn page at 21 nodes and at 81 nodes with gravity, play
frames per second) are recorded with ``record_property`` and printed, never asserted: they
depend on the machine and its load.

Skipped with a reason where chromium, Voila or playwright is missing; `.ci/run` requires them.
Playwright is imported inside the test so that collecting tests/ stays fast.
"""

from __future__ import annotations

import importlib.util
import os
import re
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


# Counts the changes of the mode picture's src over ``ms`` milliseconds: frames per second.
FPS = """ms => new Promise(resolve => {
  const img = document.querySelector('.flexarm-mode-image');
  let n = 0;
  const observer = new MutationObserver(() => { n += 1; });
  observer.observe(img, {attributes: true, attributeFilter: ['src']});
  setTimeout(() => { observer.disconnect(); resolve(1000 * n / ms); }, ms);
})"""


def press_and_time(page, label: str, presses: int) -> list[float]:
    """Press ArrowRight ``presses`` times on slider ``label``, each after the last redraw: the
    milliseconds from each keydown to the painted status line."""
    page.locator(".widget-slider", has_text=label).locator(".noUi-handle").focus()
    latency = []
    for _ in range(presses):
        page.evaluate(WATCH)
        page.keyboard.press("ArrowRight")
        latency.append(page.evaluate("() => window.__redrawn"))
    return latency


def wait_text(page, selector: str, text: str, timeout: float = 60_000) -> None:
    page.wait_for_function(
        "([s, t]) => (document.querySelector(s) || {innerText: ''}).innerText.includes(t)",
        arg=[selector, text],
        timeout=timeout,
    )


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
        start = time.perf_counter()
        page.goto(f"http://127.0.0.1:{port}/", wait_until="domcontentloaded")
        page.wait_for_selector(".flexarm-status .omega1", timeout=90_000)
        first_paint = time.perf_counter() - start
        code = page.locator(".jp-CodeCell .jp-InputArea, .cm-editor, .CodeMirror")
        assert page.locator(".jp-CodeCell").count() >= 4 and code.count() == 0, "code shown"
        text = page.locator("body").inner_text()
        for developer in ("jupyter", "papermill", "nbval", "localhost", "python 3."):
            assert developer not in text.lower(), f"developer text on the page: {developer}"
        assert page.locator("a[href='../README.md']").count() == 1, "no link to the notebooks"
        assert (readout(page, "θ1 (deg)"), readout(page, "θ2 (deg)")) == (45.0, -15.0)
        printed = page.locator(".flexarm-frequencies td.paper:not(:empty)")
        assert printed.count() == 3, "the paper's Table II (3 modes) not beside ours"

        latency = press_and_time(page, "θ2 (deg)", PRESSES)
        # the last redraw is the last value the kernel sent: wait until the page shows it
        wait_text(page, ".flexarm-status", f"θ2 = {-15 + 5 * PRESSES:g}°")
        theta1, theta2 = readout(page, "θ1 (deg)"), readout(page, "θ2 (deg)")
        shown = float(page.locator(".flexarm-frequencies td.omega").first.inner_text())
        status = page.locator(".flexarm-status").inner_text()
        image = page.locator(".flexarm-mode-image").get_attribute("src")
        # the play control animates the mode: the picture changes frame after frame
        page.locator(".widget-play button").first.click()
        page.wait_for_timeout(500)  # the first cycle's frames are drawn, later ones cached
        fps = page.evaluate(FPS, 3000)
        page.locator(".widget-play button").first.click()  # pause

        # the scale control: one step of 5 % from 15 %, stated under the picture
        page.locator(".widget-slider", has_text="drawn scale").locator(".noUi-handle").focus()
        page.keyboard.press("ArrowRight")  # the status line stays: no timing here
        wait_text(page, ".flexarm-mode-label", "20 % of the robot's size")
        assert "amplitude is arbitrary" in page.locator(".flexarm-mode-label").inner_text()

        # the pinned base: mode 1 is a rigid-body rotation; gravity greyed and unticked
        page.locator(".widget-checkbox input").check()
        wait_text(page, ".flexarm-status", "gravity prestress")
        base = page.locator(".widget-dropdown", has_text="base").locator("select")
        base.select_option("pinned")
        wait_text(page, ".flexarm-status", "pinned base")
        label = page.locator(".flexarm-mode-label").inner_text()
        gravity = page.locator(".widget-checkbox input")
        gravity_off = gravity.is_disabled() and not gravity.is_checked()
        base.select_option("clamped")
        wait_text(page, ".flexarm-status", "gravity prestress")  # the reader's setting is back

        # 81 nodes under gravity: the heavier redraw
        mesh = page.locator(".widget-dropdown", has_text="mesh").locator("select")
        mesh.select_option(label="81 nodes")
        wait_text(page, ".flexarm-status", "81 nodes", timeout=120_000)
        heavy = press_and_time(page, "θ2 (deg)", PRESSES)
        wait_text(page, ".flexarm-status", f"θ2 = {-15 + 10 * PRESSES:g}°", timeout=120_000)

        # reset to Table I
        page.locator(".flexarm-reset").click()
        wait_text(page, ".flexarm-status", "θ2 = -15°, payload 0 kg, clamped base, 21 nodes:")
        reset_status = page.locator(".flexarm-status").inner_text()

        # the arm in motion: the residual without a shaper, then with ZV and ZVD
        page.get_by_text("The arm in motion").click()
        residual = {}
        for name in ("none", "ZV", "ZVD"):
            if name != "none":
                button = page.locator(".widget-toggle-button", has_text=re.compile(f"^{name}$"))
                button.click()
                wait_text(page, ".flexarm-motion", f"Shaper: {name}")
            else:
                wait_text(page, ".flexarm-motion", "Shaper: none", timeout=120_000)
            summary = page.locator(".flexarm-motion").inner_text()
            residual[name] = float(re.search(r"residual ([\d.e+-]+) mm", summary).group(1))
        motion_image = page.locator(".flexarm-motion-image").get_attribute("src")
        browser.close()

    assert theta2 == -15.0 + 5 * PRESSES, f"the keyboard moved θ2 to {theta2}"
    assert "21 nodes" in status and "clamped base" in status, status
    robot = fa.paper_manipulator(joint_angles_deg=(theta1, theta2))
    expected = round(float(fa.modal(robot, nodes=21, n_modes=6).omega[0]), 4)
    assert shown == expected, f"page shows ω1 = {shown}, flexarm gives {expected}"
    assert image and image.startswith("blob:"), "no figure drawn"
    assert fps >= 1.0, f"play changed the picture {fps:.1f} times a second"
    assert "rigid-body rotation" in label, label
    assert gravity_off, "gravity stays ticked or enabled on the pinned base"
    assert "gravity" not in reset_status, reset_status
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, -15.0))
    move = fa.simulate(robot, move_time=1.0, angle_deg=90.0, nodes=21, n_modes=6, start_deg=45.0)
    assert residual["none"] == float(f"{1e3 * move.residual_amplitude:.3g}"), residual
    assert residual["ZVD"] < residual["ZV"] < 0.1 * residual["none"], residual
    assert motion_image and motion_image.startswith("blob:"), "no motion figure drawn"
    assert not errors, errors
    timings = {
        "first_paint_s": round(first_paint, 1),
        "redraw_median_ms_21_nodes": round(statistics.median(latency), 1),
        "redraw_median_ms_81_nodes_gravity": round(statistics.median(heavy), 1),
        "play_fps": round(fps, 1),
    }
    for name, value in timings.items():
        record_property(name, value)
    print(f"timings (not asserted; the machine's load counts): {timings}")
    print(f"keypress to redrawn page, 21 nodes: {latency}; 81 nodes, gravity: {heavy}")

    proc.send_signal(signal.SIGINT)  # Ctrl-C, as in `make explore`
    assert proc.wait(timeout=30) == 0, "voila did not stop cleanly on SIGINT"
