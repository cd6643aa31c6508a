"""The Python module's cost per run: egress.simulate_many over the runs of studies/grid.json
(288 runs, one thread, no histories, best of 3) against the C++ batch runner's time per run
on the same runs (the sum of egress-study's timings.csv, one thread: simulate() alone).

    PYTHONPATH=build/python python3 bench/python_overhead.py

Prints both per-run times and their ratio (target: within 5 %, bench/README.md).
"""

import csv
import itertools
import json
import os
import tempfile
import time
from pathlib import Path

import egress

STUDIES = Path(__file__).resolve().parents[1] / "studies"


def grid_runs():
    design = json.loads((STUDIES / "grid.json").read_text())
    names, pointers, levels = [], [], []
    for f in design["factors"]:
        names.append(f["name"])
        pointer = f["path"] if f["path"].startswith("/") else "/" + f["path"].replace(".", "/")
        pointers.append(pointer)
        levels.append([str(STUDIES / v) if isinstance(v, str) else v for v in f["values"]])
    runs = []
    # egress-study's order: the first factor varies slowest (run_id order).
    for combo in itertools.product(*levels):
        runs.append(egress.load_run(STUDIES / "run.json", set=dict(zip(pointers, combo))))
    return runs


def main():
    runs = grid_runs()
    with tempfile.TemporaryDirectory() as tmp:
        egress.study(STUDIES / "grid.json", jobs=1, out=Path(tmp) / "grid")
        with open(Path(tmp) / "grid/timings.csv") as f:
            core = sum(float(r["wall_time_s"]) for r in csv.DictReader(f))
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        results = egress.simulate_many(runs, jobs=1)
        best = min(best, time.perf_counter() - t0)
    assert len(results) == len(runs)
    n = len(runs)
    print(f"runs: {n}; load average {os.getloadavg()[0]:.2f}")
    print(f"C++ batch runner (simulate only): {1e3 * core / n:.3f} ms per run")
    print(f"egress.simulate_many, 1 thread:    {1e3 * best / n:.3f} ms per run")
    print(f"ratio: {best / core:.4f}")


if __name__ == "__main__":
    main()
