"""The Python module `egress` against the programs: the same bits (summary, history, a study's
summary.csv, an optimisation's best.json), errors as exceptions, Ctrl-C as KeyboardInterrupt,
determinism of simulate_many across thread counts, the numpy fallback, the worked example.

Run by CTest (python.pytest) with PYTHONPATH=build/python and the programs' paths in the
environment (EGRESS_SIM, EGRESS_STUDY, EGRESS_OPTIMIZE, EGRESS_SOURCE_DIR).
"""

import json
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pandas as pd
import pytest

import egress

SOURCE = Path(os.environ.get("EGRESS_SOURCE_DIR", Path(__file__).resolve().parents[2]))
STUDIES = SOURCE / "studies"
RUN = STUDIES / "run.json"


def program(name: str) -> str:
    return os.environ[f"EGRESS_{name.upper()}"]


def without_wall_time(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


def test_simulate_is_egress_sim_bit_for_bit(tmp_path):
    subprocess.run([program("sim"), str(RUN), "--out", str(tmp_path / "sim")], check=True,
                   capture_output=True)
    result = egress.simulate(egress.load_run(RUN))
    summary = json.loads((tmp_path / "sim/summary.json").read_text())
    assert without_wall_time(result.summary) == without_wall_time(summary)
    # The history as the program writes it, and read back to the same doubles.
    assert result._history == (tmp_path / "sim/history.csv").read_text()
    program_history = pd.read_csv(tmp_path / "sim/history.csv", float_precision="round_trip")
    pd.testing.assert_frame_equal(result.history, program_history, check_exact=True)
    assert result.outcome == "egressed"
    assert list(result.bank.columns)[:2] == list(pd.read_csv(tmp_path / "sim/bank.csv").columns)[:2]
    # The bank as the program writes it: thinned by default, every grid point with "full".
    assert result._bank == (tmp_path / "sim/bank.csv").read_text()
    subprocess.run([program("sim"), str(RUN), "--bank-grid", "full", "--out",
                    str(tmp_path / "full")], check=True, capture_output=True)
    full = egress.simulate(egress.load_run(RUN), history=False, bank_grid="full")
    assert full._bank == (tmp_path / "full/bank.csv").read_text()
    assert len(full.bank) > len(result.bank)


def test_bank_grid_unknown_value_is_a_value_error():
    with pytest.raises(ValueError, match="bank_grid"):
        egress.simulate(RUN, bank_grid="all")
    with pytest.raises(ValueError, match="bank_grid"):
        egress.simulate_many([RUN], jobs=1, bank_grid="all")


def test_overrides_and_dicts_resolve_as_egress_sim(tmp_path):
    subprocess.run([program("sim"), str(RUN), "--set", "/bank/parametric/slope_deg=27",
                    "--set", "/driver/highest_gear=2", "--out", str(tmp_path / "sim")],
                   check=True, capture_output=True)
    summary = json.loads((tmp_path / "sim/summary.json").read_text())
    run = egress.load_run(RUN, set={"/bank/parametric/slope_deg": 27, "/driver/highest_gear": 2})
    assert without_wall_time(egress.simulate(run, history=False).summary) == \
        without_wall_time(summary)
    # A run document as a dict: references relative to the current folder.
    doc = json.loads(RUN.read_text())
    cwd = os.getcwd()
    try:
        os.chdir(STUDIES)
        from_dict = egress.load_run(doc, set=["/bank/parametric/slope_deg=27",
                                              "/driver/highest_gear=2"])
    finally:
        os.chdir(cwd)
    assert from_dict.doc == run.doc
    assert without_wall_time(egress.simulate(from_dict).summary) == without_wall_time(summary)


def test_input_errors_are_exceptions_with_every_problem():
    with pytest.raises(egress.InputError) as e:
        egress.load_run(RUN, set={"/bank/parametric/slope_deg": -5, "/driver/upshift_rpm": 0})
    problems = e.value.problems
    assert {p["pointer"] for p in problems} == {"/bank/parametric/slope_deg",
                                                "/driver/upshift_rpm"}
    assert all(p["file"] == "--set" and p["rule"] for p in problems)
    with pytest.raises(egress.InputError) as e:
        egress.load_run(STUDIES / "nope.json")
    assert "nope.json" in str(e.value)
    with pytest.raises(egress.InputError) as e:
        egress.study({"name": "bad", "base": "run.json", "factors": [{"name": "x"}]})
    assert e.value.problems
    with pytest.raises(TypeError):
        egress.load_run(42)


def test_output_errors_are_exceptions(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(egress.OutputError):
        egress.study(STUDIES / "grid.json", out=blocker / "study")


def test_study_is_egress_study(tmp_path):
    subprocess.run([program("study"), str(STUDIES / "grid.json"), "--out", str(tmp_path / "p"),
                    "-j", "2", "--quiet"], check=True, capture_output=True)
    expected = pd.read_csv(tmp_path / "p/summary.csv")
    table = egress.study(STUDIES / "grid.json", jobs=2)
    pd.testing.assert_frame_equal(table, pd.read_csv(tmp_path / "p/summary.csv",
                                                     float_precision="round_trip"),
                                  check_exact=True)
    assert len(table) == len(expected) == 288
    kept = egress.study(STUDIES / "grid.json", jobs=1, out=tmp_path / "kept")
    assert (tmp_path / "kept/summary.csv").read_bytes() == (tmp_path / "p/summary.csv").read_bytes()
    assert kept.folder == tmp_path / "kept" and kept.manifest["tool"] == "egress-study"


def test_simulate_many_is_ordered_and_deterministic():
    slopes = [10, 20, 26, 30, 34, 38]
    runs = [egress.load_run(RUN, set={"/bank/parametric/slope_deg": s}) for s in slopes]
    one = egress.simulate_many(runs, jobs=1)
    two = egress.simulate_many(runs, jobs=2)
    assert [without_wall_time(r.summary) for r in one] == \
        [without_wall_time(r.summary) for r in two]
    # In input order: each equals the run on its own.
    for run, r in zip(runs, two):
        assert without_wall_time(egress.simulate(run, history=False).summary) == \
            without_wall_time(r.summary)
    assert one[0].outcome == "egressed" and one[-1].outcome != "egressed"
    # Histories on request, the same as simulate's.
    with_history = egress.simulate_many(runs[:2], jobs=2, history=True)
    pd.testing.assert_frame_equal(with_history[1].history, egress.simulate(runs[1]).history,
                                  check_exact=True)


def test_ctrl_c_stops_a_long_call():
    runs = [egress.load_run(RUN, set={"/bank/parametric/slope_deg": 36})] * 400
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        egress.simulate_many(runs, jobs=2)
    timer.join()
    # The module is usable afterwards, and Python's own handler is back.
    assert egress.simulate_many(runs[:2], jobs=2)[0].outcome != "error"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_optimize_is_egress_optimize(tmp_path):
    subprocess.run([program("optimize"), str(STUDIES / "driver.json"), "--out",
                    str(tmp_path / "p"), "--max-evaluations", "30", "--quiet"], check=True,
                   capture_output=True)
    result = egress.optimize(STUDIES / "driver.json", max_evaluations=30, jobs=2)
    assert result.best == json.loads((tmp_path / "p/best.json").read_text())
    assert result.best_driver["lowest_gear"] >= 1
    assert len(result.evaluations) == len(pd.read_csv(tmp_path / "p/evaluations.csv"))
    # The best driver drops into a run.
    run = egress.load_run(RUN, set={"/driver": str(tmp_path / "p/best_driver.json")})
    assert run.doc["driver"]["name"] == result.best_driver["name"]


def test_check_gives_the_sheet_and_warnings(tmp_path):
    out = subprocess.run([program("sim"), str(RUN), "--check"], check=True, capture_output=True,
                         text=True).stdout
    c = egress.check(RUN)
    assert c["sheet"] == out
    assert isinstance(c["warnings"], list)
    # Water over the bank's top: the warning egress-sim prints before such a run.
    flooded = egress.check(egress.load_run(RUN, set={"/bank/water_level_m": 5}))
    assert any("water" in w for w in flooded["warnings"]), flooded["warnings"]
    assert flooded["warnings"][-1] in flooded["sheet"]


def test_numpy_fallback_has_the_same_numbers(monkeypatch):
    result = egress.simulate(RUN)
    frame = result.history
    monkeypatch.setattr(egress, "_pd", None)
    arrays = result.history
    assert set(arrays) == set(frame.columns)
    for name in ("t_s", "x_m", "pitch_deg"):
        assert list(arrays[name]) == list(frame[name])


def test_worked_example_runs(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    subprocess.run([sys.executable, str(SOURCE / "examples/slope_sweep.py"), "--out",
                    str(tmp_path)], check=True, env=env, capture_output=True, cwd=tmp_path)
    for name in ("slope_sweep.png", "probability_map.png"):
        assert (tmp_path / name).stat().st_size > 10000, name
