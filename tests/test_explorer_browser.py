"""The explorer served by Voila (as `make explore` serves it) and driven in Debian's chromium by
playwright, every control in turn: moving the theta_2 slider with the keyboard redraws the page
with flexarm's numbers; theta_1, payload, mode, phase and the drawn scale; the play control
animates the mode; the pinned base's rigid-mode label, the hub's inertia, the spring base and
its stiffness; the plane control (out-of-plane and both, gravity disabled and unticked there and
given back after); the mesh; the reset button; the motion tab (angle, time, shapers, residual);
the PD tab (kp, kd, the motor's hub: fa.closed_loop_modes' numbers); every link on the page
resolves; no JavaScript error occurs, and the server stops cleanly on Ctrl-C (SIGINT).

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
    pytest.mark.long_running,  # tens of seconds of wall (a Voila kernel, a browser): started first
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


def _default_sigint() -> None:
    """SIGINT back to its default in Voila: a shell starts a background job (``make test &``)
    with SIGINT ignored, Python keeps an inherited SIG_IGN (no KeyboardInterrupt), and Voila
    then never stopped on the test's Ctrl-C (proc.wait timed out after 180 s)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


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
        preexec_fn=_default_sigint,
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


def wait_text(page, selector: str, text: str, timeout: float = 120_000) -> None:
    page.wait_for_function(
        "([s, t]) => (document.querySelector(s) || {innerText: ''}).innerText.includes(t)",
        arg=[selector, text],
        timeout=timeout,
    )


def readout(page, label: str) -> float:
    """The value a slider shows beside its label (d3 writes a Unicode minus)."""
    text = page.locator(".widget-slider", has_text=label).locator(".widget-readout").inner_text()
    return float(text.strip().replace("\u2212", "-"))


def press(page, label: str, key: str = "ArrowRight", times: int = 1) -> None:
    """Focus slider ``label`` and press ``key`` ``times`` times (each sent on its own)."""
    page.locator(".widget-slider", has_text=label).locator(".noUi-handle").focus()
    for _ in range(times):
        page.keyboard.press(key)


def toggle(page, name: str) -> None:
    page.locator(".widget-toggle-button", has_text=re.compile(f"^{re.escape(name)}$")).click()


def cells(page, selector: str) -> list[float]:
    return [float(x.replace("\u2212", "-")) for x in page.locator(selector).all_inner_texts()]


def test_every_control_redraws_with_flexarms_numbers(server, record_property):
    from playwright.sync_api import sync_playwright

    from flexarm.study.explorer.state import FRAMES

    port, proc = server
    errors: list[str] = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), headless=True)
        page = browser.new_page(viewport={"width": 1300, "height": 1100})
        # waits, not speed tests (the speed is recorded below): a loaded machine may take long
        page.set_default_timeout(120_000)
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
        assert "notebooks/" in text, "the page does not say where the notebooks are"
        # every link on the page resolves where it is served (none did: ../README.md)
        hrefs = page.eval_on_selector_all("a[href]", "links => links.map(a => a.href)")
        broken = [h for h in hrefs if h.startswith(f"http://127.0.0.1:{port}")
                  and not page.request.get(h).ok]  # fmt: skip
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
        # the phase slider moves the picture by hand
        before = page.locator(".flexarm-mode-image").get_attribute("src")
        # paused on the last frame (1 in FRAMES), ArrowRight would not move the slider: the
        # wait below then timed out (seen under load); step back from the end instead
        last = readout(page, "phase") == FRAMES - 1
        press(page, "phase", "ArrowLeft" if last else "ArrowRight")
        page.wait_for_function(
            "s => document.querySelector('.flexarm-mode-image').src !== s",
            arg=before,
            timeout=120_000,  # a wait, not a speed test: a loaded machine may take long
        )

        # theta1, payload and mode: one step each, stated in the status and the label
        press(page, "θ1 (deg)")
        wait_text(page, ".flexarm-status", "θ1 = 50°")
        press(page, "payload m (kg)")
        wait_text(page, ".flexarm-status", "payload 0.1 kg")
        press(page, "mode")
        wait_text(page, ".flexarm-mode-label", "Mode 2")
        # the scale control: one step of 5 % from 15 %, stated under the picture
        press(page, "drawn scale")
        wait_text(page, ".flexarm-mode-label", "20 % of the robot's size")
        assert "amplitude is arbitrary" in page.locator(".flexarm-mode-label").inner_text()
        press(page, "mode", "ArrowLeft")
        wait_text(page, ".flexarm-mode-label", "Mode 1")
        press(page, "payload m (kg)", "ArrowLeft")
        wait_text(page, ".flexarm-status", "payload 0 kg")

        # the pinned base: mode 1 is a rigid-body rotation; gravity greyed and unticked; the
        # hub's inertia applies there
        gravity = page.locator(".widget-checkbox input")
        gravity.check()
        wait_text(page, ".flexarm-status", "gravity prestress")
        base = page.locator(".widget-dropdown", has_text="base").locator("select")
        base.select_option("pinned")
        wait_text(page, ".flexarm-status", "pinned base")
        label = page.locator(".flexarm-mode-label").inner_text()
        gravity_off = gravity.is_disabled() and not gravity.is_checked()
        press(page, "hub J (kg·m²)")
        wait_text(page, ".flexarm-status", "hub 0.05 kg·m²")
        # the spring base and its stiffness (shown only there)
        base.select_option("spring")
        wait_text(page, ".flexarm-status", "spring base (k = 1e+04 N·m/rad)")
        press(page, "base k (N·m/rad)", "ArrowLeft", 4)  # 1e4 -> 1e3
        wait_text(page, ".flexarm-status", "k = 1e+03 N·m/rad")
        spring_status = page.locator(".flexarm-status").inner_text()
        base.select_option("clamped")
        wait_text(page, ".flexarm-status", "gravity prestress")  # the reader's setting is back

        # the plane control: out of the plane gravity does not apply (disabled, unticked)
        toggle(page, "out-of-plane")
        wait_text(page, ".flexarm-status", "out-of-plane modes")
        out_label = page.locator(".flexarm-mode-label").inner_text()
        out_omega = cells(page, ".flexarm-frequencies td.omega")
        gravity_out = gravity.is_disabled() and not gravity.is_checked()
        toggle(page, "both")
        wait_text(page, ".flexarm-status", "modes of both planes")
        kinds = page.locator(".flexarm-frequencies td.kind").all_inner_texts()
        toggle(page, "in-plane")
        wait_text(page, ".flexarm-status", "gravity prestress")
        gravity_back = gravity.is_checked() and not gravity.is_disabled()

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

        # the arm in motion: the residual without a shaper, then with ZV and ZVD; the move's
        # angle and time
        page.get_by_text("The arm in motion").click()
        residual = {}
        for name in ("none", "ZV", "ZVD"):
            if name != "none":
                toggle(page, name)
                wait_text(page, ".flexarm-motion", f"Shaper: {name}")
            else:
                wait_text(page, ".flexarm-motion", "Shaper: none", timeout=120_000)
            summary = page.locator(".flexarm-motion").inner_text()
            residual[name] = float(re.search(r"residual ([\d.e+-]+) mm", summary).group(1))
        motion_image = page.locator(".flexarm-motion-image").get_attribute("src")
        toggle(page, "none")
        wait_text(page, ".flexarm-motion", "Shaper: none")
        press(page, "move angle (deg)")  # 90 -> 100 deg
        page.wait_for_function(
            "s => !document.querySelector('.flexarm-motion').innerText.includes(s)",
            arg=f"residual {residual['none']:g} mm",
            timeout=120_000,
        )
        press(page, "move time (s)")  # 1.0 -> 1.1 s
        wait_text(page, ".flexarm-motion", "ends at 1.10 s", timeout=120_000)
        moved = page.locator(".flexarm-motion").inner_text()

        # the arm under PD control: kp, kd and the motor's hub, one step each
        page.get_by_text("Under PD control").click()
        wait_text(page, ".flexarm-loop", "kp = 1e+04", timeout=120_000)
        press(page, "kp (N·m/rad)", times=4)  # 1e4 -> 1e5
        wait_text(page, ".flexarm-loop", "kp = 1e+05")
        press(page, "kd (N·m·s/rad)")  # 50 -> 60
        wait_text(page, ".flexarm-loop", "kd = 60")
        press(page, "hub J on the motor")  # 0.1 -> 0.15
        wait_text(page, ".flexarm-loop", "hub 0.15 kg·m²")
        loop_omega = cells(page, ".flexarm-loop td.omega")
        loop_zeta = cells(page, ".flexarm-loop td.zeta")
        loop_text = page.locator(".flexarm-loop").inner_text()
        browser.close()

    assert not broken, f"links that do not resolve on the served page: {broken}"
    assert theta2 == -15.0 + 5 * PRESSES, f"the keyboard moved θ2 to {theta2}"
    assert "21 nodes" in status and "clamped base" in status, status
    robot = fa.paper_manipulator(joint_angles_deg=(theta1, theta2))
    expected = round(float(fa.modal(robot, nodes=21, n_modes=6).omega[0]), 4)
    assert shown == expected, f"page shows ω1 = {shown}, flexarm gives {expected}"
    assert image and image.startswith("blob:"), "no figure drawn"
    assert fps >= 1.0, f"play changed the picture {fps:.1f} times a second"
    assert "rigid-body rotation" in label, label
    assert gravity_off, "gravity stays ticked or enabled on the pinned base"
    assert "spring base" in spring_status, spring_status
    assert "out of the plane" in out_label and "colour" in out_label, out_label
    robot = fa.paper_manipulator(joint_angles_deg=(50.0, theta2))
    want = fa.modal(robot, nodes=21, n_modes=6, plane="out").omega.round(4)
    assert out_omega == want.tolist(), (out_omega, want)
    assert gravity_out and gravity_back, "gravity not cleared out of the plane, or not back"
    assert {"flexible", "out of plane"} <= set(kinds), kinds
    assert "gravity" not in reset_status, reset_status
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, -15.0))
    move = fa.simulate(robot, move_time=1.0, angle_deg=90.0, nodes=21, n_modes=6, start_deg=45.0)
    assert residual["none"] == float(f"{1e3 * move.residual_amplitude:.3g}"), residual
    assert residual["ZVD"] < residual["ZV"] < 0.1 * residual["none"], residual
    assert motion_image and motion_image.startswith("blob:"), "no motion figure drawn"
    move = fa.simulate(robot, move_time=1.1, angle_deg=100.0, nodes=21, n_modes=6, start_deg=45.0)
    assert f"residual {float(f'{1e3 * move.residual_amplitude:.3g}'):g} mm" in moved, moved
    loop = fa.closed_loop_modes(robot, kp=1e5, kd=60.0, hub_inertia=0.15, nodes=21, n_modes=6)
    assert loop_omega == loop.omega.round(3).tolist(), (loop_omega, loop.omega)
    assert loop_zeta == loop.damping_ratio.round(4).tolist(), (loop_zeta, loop.damping_ratio)
    assert ("stable" if loop.stable else "unstable") in loop_text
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
    # a clean stop is what is checked, not its speed: under load Voila's shutdown of its
    # kernels took over 30 s once
    assert proc.wait(timeout=180) == 0, "voila did not stop cleanly on SIGINT"
