"""The page's fixed parts: its stylesheet (screen and print) and its script.

The script draws the plotly figures from the data the page carries, steps the arm through
its poses with the time slider (and the play button), and records any script error in
``window.pipescanErrors``; once every figure is drawn it sets ``window.pipescanReady``.
"""

from __future__ import annotations

from importlib import resources

from pipescan.errors import InputError

__all__ = ["PAGE_CSS", "PAGE_SCRIPT", "plotly_js"]

PAGE_CSS = """
:root { --pass: #1a7f37; --fail: #cf222e; --rule: #d0d7de; }
body { font: 14px/1.45 system-ui, sans-serif; margin: 0; color: #1f2328; }
header { padding: 10px 20px; border-bottom: 1px solid var(--rule); background: #f6f8fa; }
header h1 { font-size: 20px; margin: 0 0 4px; }
nav a { margin-right: 14px; }
main { padding: 0 20px 40px; max-width: 1500px; }
section { margin-top: 24px; }
h2 { border-bottom: 1px solid var(--rule); padding-bottom: 4px; }
.result { font-weight: 600; }
.result.pass { color: var(--pass); } .result.fail { color: var(--fail); }
#scene-plot { height: 640px; border: 1px solid var(--rule); }
.controls { display: flex; gap: 12px; align-items: center; margin: 8px 0; }
.controls input[type=range] { flex: 1; }
table { border-collapse: collapse; margin: 6px 0; }
th, td { border: 1px solid var(--rule); padding: 2px 8px; text-align: left; vertical-align: top; }
th { background: #f6f8fa; font-weight: 600; }
table.kv table { margin: 0; }
.pair { display: flex; gap: 16px; flex-wrap: wrap; align-items: flex-start; }
figure { margin: 10px 0; } figure img { max-width: 100%; border: 1px solid var(--rule); }
.inputs { display: flex; gap: 16px; flex-wrap: wrap; align-items: flex-start; }
.inputs h3 { margin: 4px 0; font-size: 14px; }
.sign { margin-top: 24px; width: 100%; } .sign td { width: 30%; height: 32px; }
@media print {
  @page { size: A4; margin: 14mm; }
  body { font-size: 10.5pt; }
  header, nav, .screen-only { display: none !important; }
  main { padding: 0; max-width: none; }
  .document { display: block; }
  #coverage { display: block; break-before: page; }
  #coverage figure { break-inside: avoid; }
  table { break-inside: auto; } tr { break-inside: avoid; }
  h3 { break-after: avoid; }
}
"""

PAGE_SCRIPT = """
window.pipescanErrors = window.pipescanErrors || [];
window.addEventListener('error', function (e) { window.pipescanErrors.push(String(e.message)); });
(function () {
  var T = window.pipescanTimes = {start: performance.now()};
  var P = window.PIPESCAN;
  var config = {responsive: true, displaylogo: false};
  var scene = document.getElementById('scene-plot');
  Plotly.newPlot(scene, P.scene.data, P.scene.layout, config);
  T.scene = performance.now();
  var arm = P.scene.data.findIndex(function (t) { return t.name === P.armTrace; });
  var slider = document.getElementById('time');
  var label = document.getElementById('time-label');
  var poses = P.poses;
  function show(i) {
    i = Math.max(0, Math.min(poses.t.length - 1, i | 0));
    Plotly.restyle(scene, {x: [poses.x[i]], y: [poses.y[i]], z: [poses.z[i]]}, [arm]);
    label.textContent = 't = ' + poses.t[i].toFixed(2) + ' s (' + poses.kind[i] + ')';
    slider.value = String(i);
  }
  slider.max = String(poses.t.length - 1);
  slider.addEventListener('input', function () { show(Number(slider.value)); });
  var timer = null;
  var play = document.getElementById('play');
  play.addEventListener('click', function () {
    if (timer) { clearInterval(timer); timer = null; play.textContent = 'Play'; return; }
    play.textContent = 'Pause';
    timer = setInterval(function () {
      var i = Number(slider.value) + 1;
      if (i >= poses.t.length) { i = 0; }
      show(i);
    }, 80);
  });
  window.pipescanShowPose = show;
  show(0);
  T.pose = performance.now();
  Plotly.newPlot('joints-plot', P.joints.data, P.joints.layout, config);
  T.joints = performance.now();
  Plotly.newPlot('margins-plot', P.margins.data, P.margins.layout, config);
  T.margins = performance.now();
  window.pipescanReady = true;
})();
"""


def plotly_js() -> str:
    """plotly.js (minified), from the plotly package, to inline in the page.

    Raises
    ------
    InputError
        If the plotly package is not installed.
    """
    try:
        return resources.files("plotly").joinpath("package_data/plotly.min.js").read_text(
            encoding="utf-8")  # fmt: skip
    except (ModuleNotFoundError, FileNotFoundError) as exc:
        raise InputError("plan.html needs the plotly package (pip install plotly)") from exc
