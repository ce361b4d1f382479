#!/usr/bin/python3
"""Plot of a "structure" study (studies/structure_study.h): the seed's Fig. 9-10 kind.

usage: plot_structure_history.py --in DIR

reads DIR/history.csv (t_s, ug_acc_m_s2, then <channel>_d, <channel>_v, <channel>_a_abs)
and DIR/summary.json, writes DIR/history.png: the absolute acceleration of every
recorded translational channel (up to 6) over the ground acceleration, and their
displacements relative to the ground.

runs with Debian's /usr/bin/python3 and python3-matplotlib; standard library and
matplotlib only. a missing file or column exits with status 2 naming it.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

from rq_plot_common import column, read_study  # noqa: E402

SCRIPT = "plot_structure_history.py"
MAX_CHANNELS = 6


def main():
    out_dir, cols, head, s = read_study(SCRIPT, need_summary=False)
    for key in ("t_s", "ug_acc_m_s2"):
        column(SCRIPT, cols, key)
    chans = [h[: -len("_a_abs")] for h in head if h.endswith("_a_abs")]
    chans = [c for c in chans if c.split("_")[-1] in ("ux", "uy", "uz")][:MAX_CHANNELS]
    title = ""
    if s:
        title = "{} ({}), {} free DOFs".format(os.path.basename(s.get("model", "")),
                                              s.get("integrator", ""), s.get("free_dofs", "?"))
    t = cols["t_s"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    ax1.plot(t, cols["ug_acc_m_s2"], color="0.5", lw=1.0, label="ground")
    for c in chans:
        ax1.plot(t, cols[c + "_a_abs"], lw=1.0, label=c.replace("_", " "))
        ax2.plot(t, cols[c + "_d"], lw=1.0, label=c.replace("_", " "))
    ax1.set_ylabel("absolute acceleration (m/s²)")
    ax2.set_ylabel("displacement rel. to ground (m)")
    ax2.set_xlabel("time (s)")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    if title:
        ax1.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "history.png"), dpi=110)


if __name__ == "__main__":
    main()
