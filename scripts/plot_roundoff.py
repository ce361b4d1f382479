#!/usr/bin/python3
"""Plots of the round-off study of seed §6.1 (Fig. 7 and error against time step).

usage: plot_roundoff.py --in DIR

reads DIR/roundoff.json and the trace CSVs it lists (header ``t,x,x_ref``), writes
  DIR/fig7_displacement.png  the seed's Fig. 7: displacement against time, rows
                             dt = 1e-6 s and 1e-8 s, columns with / without contact;
                             reference, exact scheme(s) and Newmark (total form)
  DIR/error_vs_dt.png        max |x - x_ref| against dt, log-log, one line per method,
                             with and without contact

runs with Debian's /usr/bin/python3 and python3-matplotlib (3.6); standard library and
matplotlib only. bad input (missing file, missing key) exits with status 2 and a
message naming the file and the key.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
from matplotlib.lines import Line2D  # noqa: E402

FIG7_DTS_S = (1e-6, 1e-8)
CASES = ("contact", "free")
CASE_TITLES = {"contact": "with contact force H", "free": "without contact force H"}
ZERO_ERROR_FLOOR_M = 1e-17  # where an error of exactly 0 is drawn
MAX_POINTS_PER_LINE = 4000  # min/max buckets: spikes survive the thinning
FAMILY_ORDER = ("exact", "newmark", "cvode", "ida")
FAMILY_MARKERS = {"exact": "os", "newmark": "DP", "cvode": "^v", "ida": "<>", "other": "*h"}
FAMILY_LINESTYLES = {"exact": "-", "newmark": "--", "cvode": "-.", "ida": ":"}


class InputError(Exception):
    pass


def require(obj, key, where):
    if not isinstance(obj, dict) or key not in obj:
        raise InputError(f"{where}: missing key '{key}'")
    return obj[key]


def same_dt(a, b):
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b))


def dt_text(dt):
    exponent = math.log10(dt)
    if abs(exponent - round(exponent)) < 1e-9:
        return f"10$^{{{int(round(exponent))}}}$"
    return f"{dt:.3g}"


def load_study(in_dir):
    path = os.path.join(in_dir, "roundoff.json")
    try:
        with open(path, encoding="utf-8") as f:
            study = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from e
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON ({e})") from e
    runs = require(study, "runs", path)
    traces = study.get("traces", [])
    if not isinstance(runs, list) or not isinstance(traces, list):
        raise InputError(f"{path}: 'runs' and 'traces' must be lists")
    # adaptive runs (dt_s null) have no step to plot against: the report lists them
    runs = [r for r in runs if not (isinstance(r, dict) and r.get("dt_s", 0) is None)]
    study["runs"] = runs
    for i, run in enumerate(runs):
        where = f"{path}: runs[{i}]"
        for key in ("method", "case", "dt_s", "status"):
            require(run, key, where)
        run.setdefault("label", run["method"])
        run.setdefault("family", family_of(run["method"]))
        try:
            run["dt_s"] = float(run["dt_s"])
        except (TypeError, ValueError) as e:
            raise InputError(f"{where}.dt_s: expected a number, got {run['dt_s']!r}") from e
        if not run["dt_s"] > 0:
            raise InputError(f"{where}.dt_s: expected > 0, got {run['dt_s']!r}")
    for i, trace in enumerate(traces):
        where = f"{path}: traces[{i}]"
        for key in ("case", "dt_s", "method", "file"):
            require(trace, key, where)
        trace["dt_s"] = float(trace["dt_s"])
    return study


def family_of(method):
    for family in FAMILY_ORDER:
        if method.startswith(family):
            return family
    return "other"


def read_trace(path):
    """returns (t, x, x_ref) lists; non-finite values become nan (drawn as gaps)."""
    t, x, x_ref = [], [], []
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None or [h.strip() for h in header[:3]] != ["t", "x", "x_ref"]:
            raise InputError(f"{path}: expected the header 't,x,x_ref', got {header}")
        for line, row in enumerate(reader, start=2):
            if not row:
                continue
            try:
                values = [float(v) for v in row[:3]]
            except ValueError as e:
                raise InputError(f"{path}:{line}: not a number in {row}") from e
            if len(values) < 3:
                raise InputError(f"{path}:{line}: expected 3 columns, got {len(values)}")
            values = [v if math.isfinite(v) else math.nan for v in values]
            t.append(values[0])
            x.append(values[1])
            x_ref.append(values[2])
    return t, x, x_ref


def thin(t, y, max_points=MAX_POINTS_PER_LINE):
    """keeps the min and the max of each of max_points/2 buckets, in time order."""
    n = len(t)
    if n <= max_points:
        return t, y
    buckets = max_points // 2
    out_t, out_y = [], []
    for b in range(buckets):
        lo, hi = b * n // buckets, (b + 1) * n // buckets
        if hi <= lo:
            continue
        idx = [i for i in range(lo, hi) if not math.isnan(y[i])]
        if not idx:
            out_t.append(t[lo])
            out_y.append(math.nan)
            continue
        i_min = min(idx, key=y.__getitem__)
        i_max = max(idx, key=y.__getitem__)
        for i in sorted({i_min, i_max}):
            out_t.append(t[i])
            out_y.append(y[i])
    return out_t, out_y


def finite_range(values):
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return None
    return min(finite), max(finite)


class RunIndex:
    """the runs by (case, dt, method), to label traces."""

    def __init__(self, study):
        self.runs = study["runs"]
        self.by_method = {}
        for run in self.runs:
            self.by_method.setdefault(run["method"], run)

    def find(self, case, dt, method):
        for run in self.runs:
            if run["case"] == case and run["method"] == method and same_dt(run["dt_s"], dt):
                return run
        return None

    def family(self, method):
        run = self.by_method.get(method)
        return run["family"] if run else family_of(method)


def plot_fig7(study, in_dir, out_path):
    index = RunIndex(study)
    fig, axes = plt.subplots(len(FIG7_DTS_S), len(CASES), figsize=(13, 8), squeeze=False)
    styles = {"exact": dict(color="tab:blue", lw=2.4, alpha=0.75),
              "newmark": dict(color="tab:red", lw=1.3, ls="--")}
    for row, dt in enumerate(FIG7_DTS_S):
        for col, case in enumerate(CASES):
            ax = axes[row][col]
            ax.set_title(f"{CASE_TITLES[case]}, $\\Delta t$ = {dt_text(dt)} s")
            ax.set_xlabel("time t [s]")
            ax.set_ylabel("displacement x [m]")
            ax.grid(True, alpha=0.3)
            wanted = [tr for tr in study.get("traces", [])
                      if tr["case"] == case and same_dt(tr["dt_s"], dt)
                      and (index.family(tr["method"]) == "exact"
                           or tr["method"].startswith("newmark-total"))]
            reference = None
            curves = []
            for tr in sorted(wanted, key=lambda tr: (index.family(tr["method"]) != "exact",
                                                     tr["method"])):
                path = os.path.join(in_dir, tr["file"])
                try:
                    t, x, x_ref = read_trace(path)
                except OSError as e:
                    print(f"plot_roundoff: {path}: cannot read ({e.strerror}); skipped",
                          file=sys.stderr)
                    continue
                if reference is None or len(t) > len(reference[0]):
                    reference = (t, x_ref)
                run = index.find(case, dt, tr["method"])
                label = run["label"] if run else tr["method"]
                if run and run.get("status") == "failed":
                    label += " (failed)"
                curves.append((t, x, label, index.family(tr["method"])))
            if reference is None:
                ax.text(0.5, 0.5, "no trace", ha="center", va="center", transform=ax.transAxes,
                        color="0.4")
                continue
            ref_range = finite_range(reference[1])
            limits = None
            if ref_range:
                span = max(ref_range[1] - ref_range[0], 1e-12)
                limits = [ref_range[0] - 0.08 * span, ref_range[1] + 0.08 * span]
            notes = []
            for t, x, label, family in curves:
                rng = finite_range(x)
                if rng is None:
                    label += " (no finite value)"
                elif limits and (rng[0] < limits[0] - 2 * span or rng[1] > limits[1] + 2 * span):
                    notes.append(f"{label}: x from {rng[0]:.3g} to {rng[1]:.3g} m, clipped")
                    label += " (off scale)"
                elif limits:
                    limits = [min(limits[0], rng[0]), max(limits[1], rng[1])]
                tt, xx = thin(t, x)
                ax.plot(tt, xx, label=label, zorder=2,
                        **styles.get(family, dict(color="tab:green", lw=1.2)))
            tt, rr = thin(*reference)
            ax.plot(tt, rr, color="black", lw=0.7, label="reference (closed form)", zorder=3)
            labels = [c[2] for c in curves] + ["reference"]
            ncol = 3 if sum(len(lb) for lb in labels) < 75 else 1
            rows = math.ceil(len(labels) / ncol)
            if limits:
                # headroom above the curves for the legend.
                headroom = 0.1 + 0.1 * rows
                ax.set_ylim(limits[0], limits[1] + headroom * (limits[1] - limits[0]))
            ax.legend(loc="upper center", ncol=ncol, fontsize=8, framealpha=0.9)
            if notes:
                ax.text(0.99, 0.02, "\n".join(notes), transform=ax.transAxes, ha="right",
                        va="bottom", fontsize=7, color="0.3")
    fig.suptitle("Seed §6.1, Fig. 7: displacement response for very small time increments")
    fig.tight_layout()
    fig.savefig(out_path, dpi=150)
    plt.close(fig)


def plot_error_vs_dt(study, out_path):
    runs = study["runs"]
    labels = []
    for family in FAMILY_ORDER + ("other",):
        for run in runs:
            if run["family"] == family and run["label"] not in labels:
                labels.append(run["label"])
    for run in runs:
        if run["label"] not in labels:
            labels.append(run["label"])
    cmap = plt.get_cmap("tab10")
    family_of_label = {run["label"]: run["family"] for run in runs}
    # per label: a colour, and a marker of its family; the n-th label of a family takes
    # the family's n-th marker, open and larger when n is odd, so coinciding points of
    # two methods both stay visible.
    styles = {}
    seen_in_family = {}
    for i, label in enumerate(labels):
        family = family_of_label.get(label, "other")
        n = seen_in_family.get(family, 0)
        seen_in_family[family] = n + 1
        markers = FAMILY_MARKERS.get(family, FAMILY_MARKERS["other"])
        color = cmap(i % 10)
        style = dict(color=color, marker=markers[(n // 2) % len(markers)],
                     ls=FAMILY_LINESTYLES.get(family, "-"), lw=1.4)
        if n % 2:
            style.update(ms=10, mfc="none", mew=1.6)
        else:
            style.update(ms=6)
        styles[label] = style

    fig, axes = plt.subplots(1, len(CASES), figsize=(13, 5.8), squeeze=False)
    axes = axes[0]
    any_floor = False
    any_failed = False
    for ax, case in zip(axes, CASES):
        case_runs = [r for r in runs if r["case"] == case]
        ok_errors = []
        n_failed_labels = 0
        for label in labels:
            points, failed = [], []
            for r in sorted((r for r in case_runs if r["label"] == label),
                            key=lambda r: r["dt_s"]):
                err = r.get("max_abs_error_m")
                good = (r["status"] == "ok" and isinstance(err, (int, float))
                        and math.isfinite(err))
                if not good:
                    failed.append(r["dt_s"])
                    continue
                if err == 0.0:
                    any_floor = True
                    err = ZERO_ERROR_FLOOR_M
                points.append((r["dt_s"], err))
                ok_errors.append(err)
            if points:
                ax.plot([p[0] for p in points], [p[1] for p in points], **styles[label])
            if failed:
                any_failed = True
                # failed runs: an x at the top of the panel at their dt, one row per
                # method so that two failures at one dt do not hide each other.
                y = 0.97 - 0.035 * n_failed_labels
                n_failed_labels += 1
                ax.plot(failed, [y] * len(failed), ls="none", marker="x", ms=8, mew=2,
                        color=styles[label]["color"], transform=ax.get_xaxis_transform(),
                        clip_on=False)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("time step $\\Delta t$ [s]")
        ax.set_ylabel("max |x - x$_{ref}$| [m]")
        horizons = sorted({r.get("horizon_s") for r in case_runs if r.get("horizon_s")})
        over = f" over {horizons[0]:g} s" if len(horizons) == 1 else ""
        ax.set_title(f"{CASE_TITLES[case]}: error{over}")
        ax.grid(True, which="major", alpha=0.4)
        ax.grid(True, which="minor", alpha=0.12)
        if any_floor:
            ax.axhline(ZERO_ERROR_FLOOR_M, color="0.5", lw=0.8, ls=":")
            ax.text(0.01, ZERO_ERROR_FLOOR_M, f" error exactly 0 (drawn at {ZERO_ERROR_FLOOR_M:g} m)",
                    transform=ax.get_yaxis_transform(), va="bottom", fontsize=8, color="0.35")
        dts = sorted(r["dt_s"] for r in case_runs)
        if dts and ok_errors:
            # slope-2 guide through the geometric middle of the plotted errors.
            lo, hi = dts[0], dts[-1]
            mid_dt = math.sqrt(lo * hi)
            mid_err = math.exp(0.5 * (math.log(min(ok_errors)) + math.log(max(ok_errors))))
            xs = [lo, hi]
            ax.plot(xs, [mid_err * (x / mid_dt) ** 2 for x in xs], color="0.3", ls=(0, (6, 4)),
                    lw=1.0, zorder=1)
            ax.set_ylim(min(ok_errors) / 10, max(ok_errors) * 30)
            ax.set_xlim(lo / 2, hi * 2)
        elif not case_runs:
            ax.text(0.5, 0.5, "no runs", ha="center", va="center", transform=ax.transAxes)
    handles = [Line2D([], [], label=label, **styles[label]) for label in labels]
    handles.append(Line2D([], [], color="0.3", ls=(0, (6, 4)), label="slope 2: O($\\Delta t^2$)"))
    if any_failed:
        handles.append(Line2D([], [], color="0.2", ls="none", marker="x", mew=2,
                              label="failed run (at its $\\Delta t$)"))
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 5), fontsize=9,
               frameon=False)
    fig.suptitle("Seed §6.1: maximum displacement error against time step")
    fig.tight_layout(rect=(0, 0.06 + 0.04 * ((len(handles) - 1) // 5), 1, 1))
    fig.savefig(out_path, dpi=150)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--in", dest="in_dir", required=True,
                        help="directory holding roundoff.json and the trace CSVs")
    args = parser.parse_args(argv)
    try:
        study = load_study(args.in_dir)
        fig7 = os.path.join(args.in_dir, "fig7_displacement.png")
        err = os.path.join(args.in_dir, "error_vs_dt.png")
        plot_fig7(study, args.in_dir, fig7)
        plot_error_vs_dt(study, err)
    except InputError as e:
        print(f"plot_roundoff: {e}", file=sys.stderr)
        return 2
    print(f"wrote {fig7}\nwrote {err}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
