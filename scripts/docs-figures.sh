#!/usr/bin/env bash
# Regenerates every example output quoted in README.md and docs/*.md (the blocks between
# "<!-- docs-figures:NAME -->" and "<!-- /docs-figures:NAME -->") and the report figures in
# docs/img/ from runs of the bundled studies (about 3 minutes on 2 cores, most of it the critical-
# slope sensitivity study). With --check: regenerates
# into temporary copies and fails if anything differs (CI), printing the difference.
# The blocks hold results only: no wall times, thread counts or paths. The figures are
# egress-report's PNGs, byte-identical from run to run with the same build and the same
# PLplot, cairo and fonts. Blocks of scripts/optimize-page.sh ("<!-- generated: ... -->") and
# docs/validation.md (scripts/validation-page.sh) are not touched.
# Usage: scripts/docs-figures.sh [--check] [BUILD_DIR]   (BUILD_DIR default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
dir="${1:-build}"
for p in egress-sim egress-study egress-report; do
  [ -x "$dir/$p" ] || { echo "docs-figures: $dir/$p not found (build first: scripts/run-default.sh)" >&2; exit 1; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
out="$tmp/out"
mkdir -p "$out"
quiet() {  # a program's log is shown only if it fails
  "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; echo "docs-figures: failed: $*" >&2; exit 1; }
}
jobs=$(nproc)
[ "$jobs" -gt 2 ] && jobs=2  # the results do not depend on it

# The default run.
quiet "$dir/egress-sim" studies/run.json --out "$out/run"
# The bundled studies quoted in README.md.
for s in grid limit_slope probability sensitivity_indicator sensitivity; do
  quiet "$dir/egress-study" "studies/$s.json" --out "$out/$s" -j "$jobs" --quiet
done
# docs/own-vehicle.md: a copy of the M151 as "my_vehicle.json" and the small grid shown there
# (the design as shown, with the paths made absolute for this temporary folder).
cp studies/vehicles/m151.json "$tmp/my_vehicle.json"
cat >"$out/my_grid.shown.json" <<'EOF'
{
  "name": "my_vehicle_grid",
  "base": "studies/run.json",
  "factors": [
    { "name": "vehicle", "path": "/vehicle", "values": ["my_vehicle.json"] },
    { "name": "slope_deg", "path": "/bank/parametric/slope_deg", "values": [15, 20, 25, 30] },
    { "name": "soil", "path": "/bank/soil_zones/0/soil",
      "values": ["studies/soils/sandy_loam_michigan_23.json", "studies/soils/dry_sand.json"] },
    { "name": "water_level_m", "path": "/bank/water_level_m", "values": [0, 0.5] }
  ],
  "maps": [["slope_deg", "soil"]]
}
EOF
sed -e "s|\"studies/|\"$PWD/studies/|g" -e "s|\"my_vehicle.json\"|\"$tmp/my_vehicle.json\"|" \
  "$out/my_grid.shown.json" >"$tmp/my_grid.json"
"$dir/egress-sim" studies/run.json --set "/vehicle=$tmp/my_vehicle.json" --check \
  >"$out/check.txt" 2>"$tmp/log"
"$dir/egress-sim" studies/run.json --set "/vehicle=$tmp/my_vehicle.json" \
  --set /vehicle/fording_depth_m=0.8 --check >"$out/check_warn.txt" 2>"$tmp/log"
quiet "$dir/egress-sim" studies/run.json --set "/vehicle=$tmp/my_vehicle.json" --out "$out/my_run"
quiet "$dir/egress-study" "$tmp/my_grid.json" --out "$out/my_grid" -j "$jobs" --quiet
# The report figures of docs/img/.
for d in run grid limit_slope probability sensitivity_indicator sensitivity; do quiet "$dir/egress-report" "$out/$d"; done

mkdir -p "$tmp/new"
python3 - "$out" "$tmp/new" "$check" <<'PY'
import csv, json, os, re, shutil, sys

out, new, check = sys.argv[1], sys.argv[2], sys.argv[3] == "1"

def read(path):
    with open(os.path.join(out, path), encoding="utf-8") as f:
        return f.read()

def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)

def summary_json(path):  # the summary (its wall time is in timing.json)
    s = json.loads(read(path))
    return "```json\n" + json.dumps(s, indent=2) + "\n```"

def counts(manifest):  # "136 egressed, 144 stuck, ..." in the outcomes' order, zeros left out
    c = json.loads(read(manifest))["counts_by_outcome"]
    return ", ".join(f"{n} {o}" for o, n in c.items() if n)

def runs(study):
    with open(os.path.join(out, study, "summary.csv"), encoding="utf-8") as f:
        return list(csv.DictReader(f))

def egress_map(study, name):  # a go/no-go map CSV as a Markdown table (egress fraction)
    with open(os.path.join(out, study, "maps", name), encoding="utf-8") as f:
        r = list(csv.reader(f))
    head = [r[0][0].replace("\\", " \\\\ ")] + r[0][1:]
    return table(head, [[row[0]] + [f"{float(v):.2f}" if v else "-" for v in row[1:]] for row in r[1:]])

blocks = {}
blocks["run-summary"] = summary_json("run/summary.json")
blocks["grid-outcomes"] = f"{len(runs('grid'))} runs: {counts('grid/manifest.json')}."
blocks["grid-map"] = egress_map("grid", "slope_deg__soil.csv")

# The limit search: the brackets per combination, and what a plain scan would have cost.
with open(os.path.join(out, "limit_slope", "limits.csv"), encoding="utf-8") as f:
    limits = list(csv.DictReader(f))
levels = sorted({l["water_level_m"] for l in limits}, key=float)
soils = list(dict.fromkeys(l["soil"] for l in limits))
cell = {(l["soil"], l["water_level_m"]): l for l in limits}
def bracket(l):
    if l["status"] != "ok":
        return l["status"]
    return f"{l['critical_lo']}-{l['critical_hi']} deg ({l['outcome_lo']} > {l['outcome_hi']})"
blocks["limit-table"] = table(["soil"] + [f"water {w} m" for w in levels],
                              [[s] + [bracket(cell[(s, w)]) for w in levels] for s in soils])
design = json.load(open("studies/limit_slope.json"))["design"]["factor"]
width = max(float(l["critical_hi"]) - float(l["critical_lo"]) for l in limits)
scan = round((design["to"] - design["from"]) / width) + 1
plain = scan * len(limits)
ran = len(runs("limit_slope"))
blocks["limit-runs"] = (f"{ran} runs for the {len(limits)} combinations; a plain scan at the same "
                        f"{width:.5g} deg spacing would take {scan} x {len(limits)} = {plain} runs "
                        f"({plain - ran} more).")

prob = runs("probability")
blocks["probability-runs"] = f"{len(prob)} runs: {counts('probability/manifest.json')}."
def index_table(study):
    with open(os.path.join(out, study, "sensitivity.csv"), encoding="utf-8") as f:
        idx = list(csv.DictReader(f))
    return table(
        ["factor", "first order S1 [95 % interval]", "total ST [95 % interval]", "ST rank",
         "rank resolved"],
        [[i["factor"], f"{float(i['S1']):.2f} [{float(i['S1_lo']):.2f}, {float(i['S1_hi']):.2f}]",
          f"{float(i['ST']):.2f} [{float(i['ST_lo']):.2f}, {float(i['ST_hi']):.2f}]",
          i["ST_rank"], i["ST_rank_resolved"]] for i in idx])

sens = runs("sensitivity_indicator")
flooded0 = sum(1 for r in sens if r["outcome"] == "flooded" and float(r["end_time_s"]) == 0)
blocks["sensitivity-indicator-runs"] = (
    f"{len(sens)} runs: {counts('sensitivity_indicator/manifest.json')}; "
    f"{flooded0} of the flooded runs end at t = 0 (the water at the start "
    f"is already past the M151's fording depth).")
blocks["sensitivity-indicator-indices"] = index_table("sensitivity_indicator")
crit = json.loads(read("sensitivity/manifest.json"))["sensitivity"]["critical_value"]
with open(os.path.join(out, "sensitivity", "limits.csv"), encoding="utf-8") as f:
    slopes = sorted(float(r[f"critical_{crit['column']}"]) for r in csv.DictReader(f)
                    if r["matrix"] in ("A", "B"))
q = lambda p: slopes[int(p * (len(slopes) - 1) + 0.5)]
blocks["sensitivity-critical-runs"] = (
    f"{crit['runs']} runs for {crit['points']} limit searches: "
    f"{counts('sensitivity/manifest.json')}. Critical slope over the {len(slopes)} A and B soil "
    f"samples: median {q(0.5):.2f} deg, 5 % and 95 % quantiles {q(0.05):.2f} and {q(0.95):.2f} "
    f"deg; {crit['censored_at_from']} censored at 5 deg, {crit['censored_at_to']} at 40 deg, "
    f"{crit['non_monotone']} non-monotone.")
blocks["sensitivity-critical-indices"] = index_table("sensitivity")

# egress-sim --check, trimmed to the parts docs/own-vehicle.md explains.
def sections(text, keep):
    parts, cur = [], None
    for line in text.splitlines():
        if line and not line.startswith(" "):
            cur = any(line.startswith(k) for k in keep)
        if cur:
            parts.append(line)
        elif parts and parts[-1] != "...":
            parts.append("...")
    return "```\n" + "\n".join(parts).strip() + "\n```"
check_txt = read("check.txt")
blocks["check-m151"] = sections(check_txt, ["Vehicle and scenario", "Vehicle '", "Axles", "Geometry",
                                            "Water", "Tractive", "Warnings"])
blocks["check-warnings"] = sections(read("check_warn.txt"), ["Water", "Warnings"])

blocks["my-grid-design"] = "```json\n" + read("my_grid.shown.json").strip() + "\n```"
my = json.loads(read("my_run/summary.json"))
blocks["my-run"] = f"```\noutcome: {my['outcome']}\nreason:  {my['reason']}\n```"
blocks["my-grid"] = (f"{len(runs('my_grid'))} runs: {counts('my_grid/manifest.json')}.\n\n"
                     + egress_map("my_grid", "slope_deg__soil.csv"))

tmpdir = os.path.dirname(out)
for name, text in blocks.items():  # a block never holds a path of this run's folders
    if tmpdir in text or out in text:
        sys.exit(f"docs-figures: block {name} holds a temporary path")

# Replace the blocks in README.md and docs/*.md; write the changed files (or, with --check,
# their regenerated copies) and say which block names are unknown.
files = ["README.md"] + sorted("docs/" + f for f in os.listdir("docs") if f.endswith(".md"))
pat = re.compile(r"(<!-- docs-figures:([a-z0-9-]+) -->\n)(.*?)(<!-- /docs-figures:\2 -->)", re.S)
used, bad, changed = set(), [], []
for path in files:
    text = open(path, encoding="utf-8").read()
    def sub(m):
        name = m.group(2)
        if name not in blocks:
            bad.append(f"{path}: unknown block {name}")
            return m.group(0)
        used.add(name)
        return m.group(1) + blocks[name] + "\n" + m.group(4)
    result = pat.sub(sub, text)
    opened = len(re.findall(r"<!-- docs-figures:", text))
    if opened != len(pat.findall(text)):
        bad.append(f"{path}: a docs-figures block without its end marker")
    if result != text:
        changed.append(path)
    target = os.path.join(new, path) if check else path
    os.makedirs(os.path.dirname(target) or ".", exist_ok=True)
    if check or result != text:
        with open(target, "w", encoding="utf-8") as f:
            f.write(result)
for b in bad:
    print("docs-figures: " + b, file=sys.stderr)
if bad:
    sys.exit(2)
unused = sorted(set(blocks) - used)
if unused:
    print("docs-figures: blocks quoted nowhere: " + ", ".join(unused), file=sys.stderr)

figures = {"run/figures/vehicle_on_bank.png": "default_run_vehicle_on_bank.png",
           "run/figures/vehicle_side_view.png": "default_run_vehicle_side_view.png",
           "run/figures/time_histories.png": "default_run_time_histories.png",
           "grid/figures/map_1.png": "grid_map_slope_soil.png",
           "limit_slope/figures/limit_curves.png": "study_limit_curves.png",
           "probability/figures/probability_map.png": "study_probability_map.png",
           "sensitivity/figures/sensitivity_bars.png": "study_sensitivity_bars.png",
           "sensitivity/figures/critical_values.png": "study_critical_slopes.png"}
for src, dst in figures.items():
    target = os.path.join(new, "docs", "img", dst) if check else os.path.join("docs", "img", dst)
    os.makedirs(os.path.dirname(target), exist_ok=True)
    shutil.copyfile(os.path.join(out, src), target)
if not check:
    print("docs-figures: " + (("rewrote " + ", ".join(changed)) if changed else "every block was current"))
PY
if [ $check = 1 ]; then
  status=0
  for f in README.md docs/*.md; do
    diff -u "$f" "$tmp/new/$f" || status=1
  done
  for f in "$tmp"/new/docs/img/*.png; do
    cmp -s "$f" "docs/img/$(basename "$f")" || { echo "docs/img/$(basename "$f") differs" >&2; status=1; }
  done
  if [ $status = 1 ]; then
    echo "the figures in README.md, docs/ and docs/img/ are not current: run bash scripts/docs-figures.sh and commit" >&2
    exit 1
  fi
  echo "the figures in README.md, docs/ and docs/img/ are current"
fi
