"""Start-up time of the ``pipescan`` command against ``python -c "import numpy"``.

Run: ``python benchmarks/bench_startup.py [N]`` (default 15 rounds). Each round runs, one after
the other, ``python -c "import numpy"`` (the baseline), ``python -m pipescan --help``,
``python -m pipescan fk 0 3 0.3 0`` and, if the ``pipescan`` console script is installed next
to this interpreter or on ``PATH``, the same two commands through it. The commands alternate so
that a busy machine slows them alike. It prints the median wall time of each and its ratio to
the baseline (target: at most 2.0).

Each command runs with the environment of this process, so ``PYTHONPATH=src`` measures a source
tree instead of the installed package.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

TARGET = 2.0


def commands() -> list[tuple[str, list[str]]]:
    """The label and argv of each command timed (the baseline first)."""
    py = sys.executable
    cases = [
        ("python -c 'import numpy'", [py, "-c", "import numpy"]),
        ("python -m pipescan --help", [py, "-m", "pipescan", "--help"]),
        ("python -m pipescan fk 0 3 0.3 0", [py, "-m", "pipescan", "fk", "0", "3", "0.3", "0"]),
    ]
    script = Path(py).with_name("pipescan")
    found = str(script) if script.exists() else shutil.which("pipescan")
    if found:
        cases += [
            ("pipescan --help", [found, "--help"]),
            ("pipescan fk 0 3 0.3 0", [found, "fk", "0", "3", "0.3", "0"]),
        ]
    return cases


def wall_time(argv: list[str]) -> float:
    """Wall time [s] of one run of ``argv``, which must exit 0."""
    t0 = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=False)
    elapsed = time.perf_counter() - t0
    if done.returncode != 0:
        err = done.stderr.decode(errors="replace").strip()
        raise SystemExit(f"{' '.join(argv)} exited {done.returncode}: {err}")
    return elapsed


def main(argv: list[str]) -> int:
    rounds = int(argv[0]) if argv else 15
    cases = commands()
    for _, cmd in cases:  # warm the file cache; not timed
        wall_time(cmd)
    times: dict[str, list[float]] = {label: [] for label, _ in cases}
    for _ in range(rounds):
        for label, cmd in cases:
            times[label].append(wall_time(cmd))
    medians = {label: statistics.median(ts) for label, ts in times.items()}
    base = medians[cases[0][0]]
    print(f"{rounds} rounds, median wall time, {sys.executable}")
    print(f"PYTHONPATH={os.environ.get('PYTHONPATH', '')}")
    print(f"{'command':34s} {'median [ms]':>12s} {'ratio':>7s}")
    worst = 0.0
    for label, median in medians.items():
        ratio = median / base
        if label != cases[0][0]:
            worst = max(worst, ratio)
        print(f"{label:34s} {median * 1e3:12.1f} {ratio:7.2f}")
    verdict = "ok" if worst <= TARGET else "MISSED"
    print(f"worst ratio {worst:.2f} (target <= {TARGET:.1f}): {verdict}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
