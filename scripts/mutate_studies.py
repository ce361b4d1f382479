#!/usr/bin/env python3
"""scripts/mutate_studies.py: a mutation run of the study files (docs/limits.md).

Each case changes one numeric leaf of a preset study, or of a file it names (train, model,
viaduct), to one of 0, -x, 1e300, -1e300, 1e-300, x * 1e6, x / 1e6, x * 10, x / 10,
x * 1e15, -1, 1e9, x + 0.5, ..., runs `railquake run` on it with a time limit and sorts the
outcome. Kept (and printed as BAD, the case folder left in OUT): an exit outside {0, 2, 3},
an "internal error", a timeout, and an exit-2 refusal that names neither a JSON path
(`FILE.json: /...`), nor a line (`FILE:LINE`), nor an option (`--...`).

  usage: scripts/mutate_studies.py RAILQUAKE CASES SEED OUT [--kinds k,k,...] [--timeout S]
  kinds: sdof, sdof_newmark, column, train, train_newmark, viaduct, scenario
         (default: the fast ones, sdof, sdof_newmark, column, train, train_newmark)
"""
import argparse
import copy
import json
import os
import random
import re
import shutil
import subprocess
import time

STUDIES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "studies")
EXACT = {"method": "exact", "degree": 1, "dt_s": 1e-4}
NEWMARK = {"method": "newmark", "dt_s": 1e-4}
# kind: (preset, changes to it (an "integrator" replaces the whole object), keys naming files)
KINDS = {
    "sdof": ("sdof_roundoff.json", {"t_end_s": 0.5, "integrator": EXACT}, []),
    "sdof_newmark": ("sdof_roundoff.json", {"t_end_s": 0.5, "integrator": NEWMARK}, []),
    "column": ("column_sine.json", {"t_end_s": 0.2}, [("model",)]),
    "train": ("train_sine.json", {"t_end_s": 0.3}, [("train",)]),
    "train_newmark": ("train_sine.json", {"t_end_s": 0.3, "integrator": NEWMARK}, [("train",)]),
    "viaduct": ("viaduct_sine.json", {"t_end_s": 0.1, "reduction": {"fmax_hz": 10}}, [("model",)]),
    "scenario": ("paper_scenario.json", {"t_end_s": 0.15, "structure": {"blocks": 1}},
                 [("train",), ("structure", "viaduct")]),
}
VALUES = [lambda x: 0, lambda x: -x, lambda x: 1e300, lambda x: -1e300, lambda x: 1e-300,
          lambda x: x * 1e6, lambda x: x * 1e-6, lambda x: x * 10, lambda x: x / 10,
          lambda x: x * 1e15, lambda x: -1, lambda x: 1e9, lambda x: x + 0.5,
          lambda x: x + 1 if isinstance(x, int) else x * 1.5]
NAMED = re.compile(r"\.json: /|\.json:\d+|--")


def merge(doc, changes):
    for k, v in changes.items():
        if isinstance(v, dict) and isinstance(doc.get(k), dict) and k != "integrator":
            merge(doc[k], v)
        else:
            doc[k] = copy.deepcopy(v)


def leaves(j, path=()):
    if isinstance(j, dict):
        for k, v in j.items():
            yield from leaves(v, path + (k,))
    elif isinstance(j, list):
        for i, v in enumerate(j):
            yield from leaves(v, path + (i,))
    elif isinstance(j, (int, float)) and not isinstance(j, bool):
        yield path


def get(j, path):
    for k in path:
        j = j[k]
    return j


def put(j, path, v):
    get(j, path[:-1])[path[-1]] = v


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("railquake")
    ap.add_argument("cases", type=int)
    ap.add_argument("seed", type=int)
    ap.add_argument("out")
    ap.add_argument("--kinds", default="sdof,sdof_newmark,column,train,train_newmark")
    ap.add_argument("--timeout", type=float, default=30.0)
    a = ap.parse_args()
    kinds = a.kinds.split(",")
    for k in kinds:
        if k not in KINDS:
            ap.error(f"unknown kind {k!r} (one of {', '.join(KINDS)})")
    rng = random.Random(a.seed)
    os.makedirs(a.out, exist_ok=True)
    counts, bad = {}, 0
    for n in range(a.cases):
        kind = rng.choice(kinds)
        preset, changes, refs = KINDS[kind]
        with open(os.path.join(STUDIES, preset)) as f:
            study = json.load(f)
        merge(study, changes)
        files = {}
        for key in refs:
            p = os.path.normpath(os.path.join(STUDIES, get(study, key)))
            with open(p) as f:
                files[key] = (p, json.load(f))
        target = rng.choice([None] + list(files))
        doc = study if target is None else files[target][1]
        path = rng.choice(list(leaves(doc)))
        old = get(doc, path)
        new = rng.choice(VALUES)(old)
        put(doc, path, new)
        case = os.path.join(a.out, f"case{n:04d}")
        os.makedirs(case, exist_ok=True)
        for key, (p, j) in files.items():
            q = os.path.join(case, os.path.basename(p))
            with open(q, "w") as f:
                json.dump(j, f, indent=1)
            put(study, key, q)
        study_file = os.path.join(case, "study.json")
        with open(study_file, "w") as f:
            json.dump(study, f, indent=1)
        try:
            r = subprocess.run([a.railquake, "run", study_file, "--out", os.path.join(case, "out"), "--quiet"],
                               capture_output=True, text=True, timeout=a.timeout)
            rc, err = r.returncode, (r.stderr.strip().splitlines() or [""])[-1]
        except subprocess.TimeoutExpired:
            rc, err = "timeout", ""
        counts[rc] = counts.get(rc, 0) + 1
        where = "the study" if target is None else "/".join(map(str, target))
        what = f"{kind}, {where}: /{'/'.join(map(str, path))} {old!r} -> {new!r}"
        message = err.split("error:", 1)[-1]
        if rc not in (0, 2, 3) or "internal error" in err or (rc == 2 and not NAMED.search(message)):
            bad += 1
            print(f"BAD case{n:04d}: {what}: exit {rc}: {err[:400]}", flush=True)
        else:
            shutil.rmtree(case)
        if (n + 1) % 50 == 0:
            print(f"{n + 1} cases: exits {counts}", flush=True)
    print(f"{a.cases} cases: exits {counts}; {bad} kept in {a.out}")
    return 1 if bad else 0


if __name__ == "__main__":
    t0 = time.time()
    status = main()
    print(f"{time.time() - t0:.0f} s")
    raise SystemExit(status)
