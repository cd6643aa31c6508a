#!/usr/bin/env bash
# Every file path a source comment or a document cites resolves inside the repository: a
# reference to a folder or file of the project (docs/, src/, include/, tests/, studies/, bench/,
# scripts/, tools/, examples/, python/, cmake/, fuzz/) in the tracked sources and documents names
# something that exists (relative to the top or to the citing file's folder). Not checked: paths
# built from variables ($src/...), patterns (*), outputs a command writes (results/...), and the
# names the layering test makes up on purpose (tests/layering/check_includes.cmake). Exits 1 and
# lists every stale reference with the files that cite it.
# Usage: scripts/check-references.sh
set -euo pipefail
cd "$(dirname "$0")/.."
python3 - <<'PY'
import os, re, subprocess, sys

roots = ["src", "include", "tests", "bench", "scripts", "tools", "python", "fuzz", "cmake", "docs",
         "examples", "studies", "README.md", "CMakeLists.txt"]
files = subprocess.check_output(["git", "ls-files", *roots]).decode().split()
skip_files = {"tests/layering/check_includes.cmake"}
generated = {"include/egress/version.hpp"}  # configured by CMake from src/version.hpp.in
examples = {"studies/my.json"}              # a name the docs invent for the reader's own file
pattern = re.compile(r"(?<![\w./$-])((?:docs|src|include|tests|studies|bench|scripts|tools|"
                     r"examples|python|cmake|fuzz)/[\w./+-]*\w)(\*?)")
stale = {}
for f in files:
    if f in skip_files or not os.path.isfile(f):
        continue
    try:
        text = open(f, encoding="utf-8").read()
    except UnicodeDecodeError:
        continue
    for m in pattern.finditer(text):
        ref, star = m.group(1), m.group(2)
        if star or ref in generated or ref in examples:
            continue
        here = os.path.dirname(f)
        if os.path.exists(ref) or os.path.exists(os.path.join(here, ref)):
            continue
        # A path inside a sub-project, written relative to it (python/src/module.cpp as src/...).
        if any(os.path.exists(os.path.join(top, ref)) for top in ("python",)):
            continue
        stale.setdefault(ref, set()).add(f)
for ref, where in sorted(stale.items()):
    print(f"stale reference {ref}: cited in {', '.join(sorted(where))}", file=sys.stderr)
if stale:
    sys.exit(1)
print(f"every path cited in {len(files)} files resolves")
PY
