"""What the study plot scripts share: argument parsing and reading DIR/history.csv and
DIR/summary.json (standard library only). A missing file or column exits with status 2
naming it."""

import argparse
import csv
import json
import os
import sys


def fail(script, msg):
    print(script + ": " + msg, file=sys.stderr)
    sys.exit(2)


def read_study(script, need_summary=True):
    """Parses --in DIR and returns (dir, columns {name: [floats]}, header, summary); the
    summary is {} when it is not needed and not there."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--in", dest="dir", required=True)
    args = ap.parse_args()
    hist = os.path.join(args.dir, "history.csv")
    summ = os.path.join(args.dir, "summary.json")
    for f in (hist, summ) if need_summary else (hist,):
        if not os.path.exists(f):
            fail(script, f + " not found")
    with open(hist, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        fail(script, hist + ": no samples")
    head = rows[0]
    cols = {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(head)}
    summary = {}
    if os.path.exists(summ):
        with open(summ) as f:
            summary = json.load(f)
    return args.dir, cols, head, summary


def column(script, cols, name):
    if name not in cols:
        fail(script, "history.csv: no column " + name)
    return cols[name]
