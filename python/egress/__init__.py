"""egress from Python: the engine, studies and the optimiser of the egress programs.

    import egress
    run = egress.load_run("studies/run.json", set={"/bank/parametric/slope_deg": 25})
    result = egress.simulate(run)
    result.summary["egress_time_s"], result.history["x_m"]

Every function is the programs' own code (the C++ library, through the extension egress._core):
the same resolution, validation, warnings and numbers as egress-sim, egress-study and
egress-optimize (the results cross as the programs' JSON and CSV texts, so the floats are the
same bits). Tables are pandas DataFrames, or dicts of numpy arrays where pandas is not installed.

Errors: egress.InputError (with .problems, each a dict of file, pointer, value, rule) and
egress.OutputError (.path, .reason); never a process exit. Ctrl-C stops a long call
(simulate_many, study, optimize) and raises KeyboardInterrupt; a study or optimisation so
stopped can be resumed (resume=True) into the same folder.
"""

from __future__ import annotations

import csv
import io as _io
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from . import _core

__all__ = [
    "InputError",
    "OutputError",
    "Run",
    "Result",
    "StudyResult",
    "OptimizeResult",
    "load_run",
    "simulate",
    "simulate_many",
    "check",
    "study",
    "optimize",
    "version",
]

version = _core.version


class InputError(ValueError):
    """Invalid input: every problem found, each a dict with file, pointer, value and rule."""

    def __init__(self, message: str, problems: list | None = None):
        super().__init__(message)
        self.problems = list(problems or [])


class OutputError(OSError):
    """An output file or folder could not be written (.path, .reason)."""

    def __init__(self, message: str, path: str = "", reason: str = ""):
        super().__init__(message)
        self.path = path
        self.reason = reason


_core._register_errors(InputError, OutputError)

try:  # pandas where installed; dicts of numpy arrays otherwise
    import pandas as _pd
except ImportError:  # pragma: no cover - exercised only without pandas
    _pd = None


def _table(text: str):
    """A CSV text of the programs as a DataFrame (or a dict of numpy arrays / lists)."""
    if not text:
        return None
    if _pd is not None:
        # float_precision="round_trip": the programs write round-trip decimal texts, so the
        # floats read back are the programs' bits.
        return _pd.read_csv(_io.StringIO(text), float_precision="round_trip")
    import numpy as np

    rows = list(csv.reader(_io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(header):
        column = [r[j] if j < len(r) else "" for r in body]
        try:
            out[name] = np.array([float(v) if v != "" else math.nan for v in column])
        except ValueError:
            out[name] = column
    return out


def _source(source: str | os.PathLike | Mapping[str, Any], what: str) -> tuple[str, str]:
    """(path, document text): a file path, or a dict given with a notional path in the current
    folder (relative references in it resolve from there)."""
    if isinstance(source, Mapping):
        return str(Path.cwd() / f"<{what} given in Python>.json"), json.dumps(source)
    if isinstance(source, (str, os.PathLike)):
        return os.fspath(source), ""
    raise TypeError(f"{what}: a file path or a dict, not {type(source).__name__}")


def _set_text(pointer: str, value: Any) -> str:
    """One --set PATH=VALUE: a value is JSON (a string is taken as egress-sim takes it)."""
    return f"{pointer}={value if isinstance(value, str) else json.dumps(value)}"


class Run:
    """A resolved, validated run (egress-sim's input): .doc (the document, file references
    inlined and overrides applied), .name, .file."""

    def __init__(self, core: "_core.Run"):
        self._core = core

    @property
    def doc(self) -> dict:
        return json.loads(self._core.doc)

    @property
    def name(self) -> str:
        return self._core.name

    @property
    def file(self) -> str:
        return self._core.file

    def __repr__(self) -> str:
        return f"egress.Run({self.name!r} from {self.file!r})"


class Result:
    """One run's results: .summary (the summary.json dict), .history and .bank (tables with the
    history.csv and bank.csv columns, units in their names), .outcome."""

    def __init__(self, core: "_core.Result | None", error: str = ""):
        self.error = error
        self.summary = json.loads(core.summary) if core is not None and core.summary else {}
        self._history = core.history if core is not None else ""
        self._bank = core.bank if core is not None else ""

    @property
    def outcome(self) -> str:
        return self.summary.get("outcome", "error") if not self.error else "error"

    @property
    def history(self):
        return _table(self._history)

    @property
    def bank(self):
        return _table(self._bank)

    def __repr__(self) -> str:
        t = self.summary.get("egress_time_s")
        return f"egress.Result({self.outcome}" + (f", egress at {t:.3f} s)" if t else ")")


def load_run(source, set: Mapping[str, Any] | Iterable[str] | None = None) -> Run:
    """Loads a run file (or a run document as a dict) as egress-sim does: file references
    inlined, then each override applied in order (`set`: {pointer: value} or
    ["pointer=value", ...], egress-sim's --set), then validated. InputError lists every problem."""
    path, text = _source(source, "run")
    if set is None:
        overrides: list[str] = []
    elif isinstance(set, Mapping):
        overrides = [_set_text(k, v) for k, v in set.items()]
    else:
        overrides = [str(s) for s in set]
    return Run(_core.load_run(path, text, overrides))


def _run_of(run) -> Run:
    return run if isinstance(run, Run) else load_run(run)


def simulate(run, history: bool = True, bank_grid: str = "thinned") -> Result:
    """One run (a Run, a file path or a dict), as egress-sim runs it. history=False skips the
    time histories (faster, as a study runs). bank_grid: the rows of .bank, as egress-sim's
    --bank-grid: "thinned" (straight unrutted stretches to their ends; x not evenly spaced) or
    "full" (every grid point); ValueError otherwise."""
    return Result(_core.simulate(_run_of(run)._core, history, bank_grid))


def simulate_many(runs: Sequence, jobs: int = 0, history: bool = False,
                  bank_grid: str = "thinned") -> list[Result]:
    """Many runs on the study runner's OpenMP batch (jobs threads, 0 = all cores), the GIL
    released while they run; the results in input order and the same for any jobs. A run that
    fails gives a Result whose .error says why and whose .outcome is "error". bank_grid: as
    simulate's."""
    loaded = [_run_of(r) for r in runs]
    return [Result(r, e) for r, e in
            _core.simulate_many([r._core for r in loaded], jobs, history, bank_grid)]


def check(run) -> dict:
    """egress-sim --check: {"sheet": the vehicle and scenario sheet (text), "warnings": [...]}."""
    sheet, warnings = _core.check(_run_of(run)._core)
    return {"sheet": sheet, "warnings": list(warnings)}


class StudyResult:
    """A study's outputs: .summary (summary.csv as a table), .manifest (dict), .folder."""

    def __init__(self, folder: Path, log: str):
        self.folder = folder
        self.log = log
        self.manifest = json.loads((folder / "manifest.json").read_text())
        self.summary = _table((folder / "summary.csv").read_text())


def _finish(status: str, log: str) -> None:
    if status == "refused":
        raise InputError(log.strip())
    if status == "failed":
        raise OutputError(log.strip())


def study(design, jobs: int = 0, out: str | os.PathLike | None = None, resume: bool = False):
    """Runs a design (a file path or a dict) as egress-study does and returns its summary as a
    table (a StudyResult when `out` is given: the folder is kept, and resume=True continues an
    interrupted study there). Without `out` the study runs in a temporary folder."""
    path, text = _source(design, "design")
    if out is None:
        with tempfile.TemporaryDirectory(prefix="egress-study-") as tmp:
            log, status = _core.study(path, text, str(Path(tmp) / "study"), jobs, resume)
            _finish(status, log)
            return StudyResult(Path(tmp) / "study", log).summary
    log, status = _core.study(path, text, os.fspath(out), jobs, resume)
    _finish(status, log)
    return StudyResult(Path(out), log)


class OptimizeResult:
    """An optimisation's outputs: .best (best.json), .best_driver (a driver dict a run takes),
    .evaluations and .comparison (tables), .manifest, .folder."""

    def __init__(self, folder: Path, log: str):
        self.folder = folder
        self.log = log
        self.best = json.loads((folder / "best.json").read_text())
        self.best_driver = json.loads((folder / "best_driver.json").read_text())
        self.manifest = json.loads((folder / "manifest.json").read_text())
        self.evaluations = _table((folder / "evaluations.csv").read_text())
        self.comparison = _table((folder / "comparison.csv").read_text())


def optimize(problem, jobs: int = 0, out: str | os.PathLike | None = None,
             max_evaluations: int | None = None, resume: bool = False,
             scan: int | None = None) -> OptimizeResult:
    """Runs a driver search (a file path or a dict) as egress-optimize does. Without `out` it
    runs in a temporary folder whose contents are read into the result."""
    path, text = _source(problem, "driver search")
    budget = int(max_evaluations or 0)
    levels = int(scan or 0)
    if out is None:
        with tempfile.TemporaryDirectory(prefix="egress-optimize-") as tmp:
            folder = Path(tmp) / "optimize"
            log, status = _core.optimize(path, text, str(folder), jobs, budget, resume, levels)
            result = OptimizeResult(folder, log)
            result.folder = None
            return result
    log, status = _core.optimize(path, text, os.fspath(out), jobs, budget, resume, levels)
    return OptimizeResult(Path(out), log)
