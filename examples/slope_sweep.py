"""A worked example of the Python module: sweep the bank slope for the default run with
simulate_many, plot egress time and outcome, then run the bundled probability study and plot
its go/no-go map from the DataFrame.

    PYTHONPATH=build/python python3 examples/slope_sweep.py --out results/examples

Writes slope_sweep.png and probability_map.png into --out (default: the current folder).
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt  # noqa: E402

import egress  # noqa: E402

STUDIES = Path(__file__).resolve().parents[1] / "studies"


def sweep(out: Path) -> None:
    slopes = [s / 2 for s in range(20, 81)]  # 10 to 40 deg by 0.5
    runs = [egress.load_run(STUDIES / "run.json", set={"/bank/parametric/slope_deg": s})
            for s in slopes]
    results = egress.simulate_many(runs, jobs=0)  # all cores, the GIL released
    fig, ax = plt.subplots(figsize=(7, 4))
    ok = [(s, r.summary["egress_time_s"]) for s, r in zip(slopes, results)
          if r.outcome == "egressed"]
    ax.plot([s for s, _ in ok], [t for _, t in ok], "o-", color="tab:green", label="egressed")
    failed = sorted({r.outcome for r in results} - {"egressed"})
    for outcome, marker in zip(failed, "xs^v+"):
        xs = [s for s, r in zip(slopes, results) if r.outcome == outcome]
        ax.plot(xs, [0] * len(xs), marker, linestyle="none", label=outcome)
    ax.set_xlabel("bank slope [deg]")
    ax.set_ylabel("egress time [s] (0: no egress)")
    ax.set_title("M151, default run: egress time against slope")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "slope_sweep.png", dpi=120)
    limit = max(s for s, _ in ok) if ok else None
    print(f"steepest slope climbed: {limit} deg")


def probability_map(out: Path) -> None:
    table = egress.study(STUDIES / "probability.json", jobs=0)
    table["egressed"] = table["outcome"] == "egressed"
    grid = table.pivot_table(index="water_level_m", columns="slope_deg", values="egressed",
                             aggfunc="mean")
    fig, ax = plt.subplots(figsize=(6, 3))
    image = ax.imshow(grid.values, vmin=0, vmax=1, cmap="RdYlGn", aspect="auto", origin="lower")
    ax.set_xticks(range(len(grid.columns)), [f"{c:g}" for c in grid.columns])
    ax.set_yticks(range(len(grid.index)), [f"{i:g}" for i in grid.index])
    ax.set_xlabel("bank slope [deg]")
    ax.set_ylabel("water level [m]")
    for i in range(grid.shape[0]):
        for j in range(grid.shape[1]):
            ax.text(j, i, f"{grid.values[i, j]:.2f}", ha="center", va="center")
    fig.colorbar(image, label="fraction of soil samples egressed")
    ax.set_title("Egress probability, uncertain Michigan sandy loam")
    fig.tight_layout()
    fig.savefig(out / "probability_map.png", dpi=120)
    print(grid.round(3).to_string())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("."))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    sweep(args.out)
    probability_map(args.out)


if __name__ == "__main__":
    main()
