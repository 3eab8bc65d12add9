"""The plan page in a real browser: headless Chromium from Debian's packages, network off.

The page must load with no script error and no network request, draw the 3D scene (a
screenshot with real content), move the arm when the time slider moves, and print the
scan-plan document alone. Skipped, saying why, only where no Chromium is installed
(``.ci/run`` installs Debian's ``chromium``).
"""

from __future__ import annotations

import io

import numpy as np
import pytest
from cdp import Browser, find_chromium

CHROMIUM = find_chromium()
pytestmark = pytest.mark.skipif(
    CHROMIUM is None,
    reason="no Chromium on this machine: install Debian's chromium (apt-get install chromium) "
    "to run the plan page in a browser",
)


@pytest.fixture(scope="module")
def page(small_plan_page):
    """The small plan's page loaded in Chromium with the network off, after it is drawn."""
    plan, path = small_plan_page
    browser = Browser(CHROMIUM)
    try:
        browser.call("Network.emulateNetworkConditions", offline=True, latency=0,
                     downloadThroughput=-1, uploadThroughput=-1)  # fmt: skip
        browser.call("Page.navigate", url=path.as_uri())
        browser.wait_for(
            "window.pipescanReady === true || (window.pipescanErrors || []).length > 0",
            timeout=180,  # a busy machine draws WebGL slowly in software
        )
        browser.pump(1.0)  # late requests and errors arrive too
        yield plan, path, browser
    finally:
        browser.close()


def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def test_no_script_error(page):
    _, _, browser = page
    assert browser.evaluate("window.pipescanReady") is True
    assert browser.evaluate("window.pipescanErrors") == []
    assert browser.events_named("Runtime.exceptionThrown") == []
    errors = [e for e in browser.events_named("Log.entryAdded")
              if e["entry"]["level"] == "error"]  # fmt: skip
    assert errors == []


def test_no_network_request(page):
    _, path, browser = page
    requested = [e["request"]["url"] for e in browser.events_named("Network.requestWillBeSent")]
    assert path.as_uri() in requested  # the page itself, read from the disk
    others = [u for u in requested if u != path.as_uri() and not u.startswith("data:")]
    assert others == []
    assert browser.events_named("Network.loadingFailed") == []


def test_scene_has_real_content(page):
    _, _, browser = page
    img = _pixels(browser.screenshot("#scene-plot"))
    assert img.shape[0] > 400 and img.shape[1] > 800
    not_white = np.any(img < 235, axis=-1).mean()
    assert not_white > 0.05  # pipes, path, axes: far more than an empty plot's frame
    colours = np.unique(img.reshape(-1, 3) // 16, axis=0)
    assert len(colours) > 40  # shaded surfaces and coloured lines, not a blank canvas
    gl = browser.evaluate("document.querySelectorAll('#scene-plot canvas').length")
    assert gl >= 1  # the WebGL scene drew


def test_arm_moves_with_the_slider(page):
    plan, _, browser = page
    from pipescan.kinematics.forward import forward

    arm = "document.getElementById('scene-plot').data.find(t => t.name === 'manipulator')"
    before = browser.evaluate(f"[{arm}.x, {arm}.y, {arm}.z]")
    shot0 = _pixels(browser.screenshot("#scene-plot"))
    k = browser.evaluate("window.PIPESCAN.poses.kind.indexOf('sweep')")  # the arm on the pipe
    assert k > 0
    browser.evaluate(
        f"(() => {{ const s = document.getElementById('time'); s.value = '{k}';"
        " s.dispatchEvent(new Event('input')); })()"
    )
    browser.pump(0.5)
    after = np.array(browser.evaluate(f"[{arm}.x, {arm}.y, {arm}.z]"), dtype=float).T
    assert not np.allclose(np.array(before, dtype=float).T, after)
    label = browser.evaluate("document.getElementById('time-label').textContent")
    t = float(label.split("=")[1].split("s")[0])
    # the arm's tip is the transducer point of the forward model at the sample at that time
    traj = plan.trajectory
    i = int(np.argmin(np.abs(np.asarray(traj.t) - t)))
    tip = np.asarray(forward(plan.manipulator.design, np.asarray(traj.q)[i]))[:3]
    assert np.allclose(after[-1], tip, atol=2e-3)
    shot1 = _pixels(browser.screenshot("#scene-plot"))
    assert np.any(shot0 != shot1, axis=-1).mean() > 1e-4  # and the picture changed


def test_print_shows_the_scan_plan_document_alone(page):
    _, _, browser = page
    browser.call("Emulation.setEmulatedMedia", media="print")
    try:
        shown = browser.evaluate(
            "['scene', 'charts', 'checks', 'scan-plan', 'coverage'].map(id =>"
            " getComputedStyle(document.getElementById(id)).display)"
        )
    finally:
        browser.call("Emulation.setEmulatedMedia", media="")
    assert shown[:3] == ["none", "none", "none"]
    assert "none" not in shown[3:]
    pdf = browser.call("Page.printToPDF", printBackground=False)["data"]
    import base64

    data = base64.b64decode(pdf)
    assert data.startswith(b"%PDF") and data.count(b"/Type /Page") >= 2
