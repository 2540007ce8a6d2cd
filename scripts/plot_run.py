#!/usr/bin/python3
"""Figures of an `uneven bench` results folder (issue 8): PNG and SVG into RESULTS/figures/.

    /usr/bin/python3 scripts/plot_run.py RESULTS_DIR [--pair ID] [--out DIR]

Needs the folder of a run with --save-trajectories (trajectories/, tracking/, map.ply) for the
trajectory figures; the distributions need only runs.csv. Figures:
  trajectories      top view: terrain height, non-traversable cells, trajectories coloured by speed
  pair_N_profiles   v_x, a_x, a_y, curvature and cos(xi) against time with the limits, per variant
  pair_N_tracking   planned against driven path, and the tracking error over time
  distributions     planning time, mean curvature and tracking error per variant (box plots)
  sweep_KEY         each metric against the parameter, for a one-key grid
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import uneven_files as uf  # noqa: E402


def save(fig, out, name):
    paths = []
    for ext in ("png", "svg"):
        p = os.path.join(out, f"{name}.{ext}")
        fig.savefig(p, dpi=130, bbox_inches="tight")
        paths.append(p)
    plt.close(fig)
    print("figure      ", paths[0])
    return paths


def traj_file(run, k, pair, kind="trajectories"):
    return os.path.join(run, kind, f"v{k}-pair{pair}.csv")


def terrain_background(ax, grid):
    xs, ys = grid["xs"], grid["ys"]
    h = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.025
    extent = (xs[0] - h, xs[-1] + h, ys[0] - h, ys[-1] + h)
    im = ax.imshow(grid["z"], origin="lower", extent=extent, cmap="Greys_r", interpolation="nearest")
    blocked = np.ma.masked_where(grid["traversable"] > 0, np.ones_like(grid["z"]))
    ax.imshow(blocked, origin="lower", extent=extent, cmap="Reds", vmin=0, vmax=1.6, alpha=0.45,
              interpolation="nearest")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    return im


def plot_trajectories(run, variants, pairs, lim, out, most):
    grid = uf.read_map_ply(os.path.join(run, "map.ply"))
    shown = variants[:4]  # the paper compares four methods
    fig, axes = plt.subplots(1, len(shown), figsize=(6.2 * len(shown), 5.6), squeeze=False)
    lc = None
    for k, (name, _) in enumerate(shown):
        ax = axes[0][k]
        im = terrain_background(ax, grid)
        n = 0
        for p in pairs[:most]:
            path = traj_file(run, k, p["pair_id"])
            if not os.path.exists(path):
                continue
            t = uf.read_columns(path)
            # Every 10th sample (0.1 s, <= 5 cm apart): the same picture at map scale, a tenth of the SVG.
            keep = np.unique(np.r_[np.arange(0, len(t["x"]), 10), len(t["x"]) - 1])
            pts = np.column_stack([t["x"][keep], t["y"][keep]])
            vx = t["vx"][keep]
            segs = np.stack([pts[:-1], pts[1:]], axis=1)
            # Colour = speed |v_x|; reverse stretches (v_x < 0) dashed.
            mid = 0.5 * (vx[:-1] + vx[1:])
            lc = LineCollection(segs, cmap="viridis", norm=plt.Normalize(0, lim["vx"]), linewidths=1.8,
                                linestyles=[(0, (2, 1.5)) if v < 0 else "solid" for v in mid])
            lc.set_array(np.abs(mid))
            ax.add_collection(lc)
            ax.plot(t["x"][0], t["y"][0], "o", ms=5, mfc="white", mec="black", mew=0.8)
            ax.plot(t["x"][-1], t["y"][-1], "*", ms=9, mfc="red", mec="black", mew=0.6)
            n += 1
        ax.set_title(f"{name}: {n} trajectories", fontsize=10)
    fig.colorbar(im, ax=axes[0].tolist(), label="terrain height z [m]", shrink=0.8, pad=0.02)
    if lc is not None:
        fig.colorbar(lc, ax=axes[0].tolist(), label="speed |v_x| [m/s] (reverse dashed)", shrink=0.8,
                     pad=0.06)
    axes[0][0].plot([], [], "o", mfc="white", mec="black", label="start")
    axes[0][0].plot([], [], "*", mfc="red", mec="black", label="goal")
    handles, _ = axes[0][0].get_legend_handles_labels()
    handles.append(matplotlib.patches.Patch(color="tab:red", alpha=0.45, label="not traversable (yaw 0)"))
    axes[0][0].legend(handles=handles, loc="upper left", fontsize=8, framealpha=0.9)
    return save(fig, out, "trajectories")


def choose_pair(run, variants, rows, wanted):
    """The requested pair, else the tracked pair whose variants differ most: in their worst limit
    violation on the terrain first, in tracking error second."""
    if wanted is not None:
        return str(wanted)
    by_pair = {}
    for r in rows:
        e, v = uf.number(r["tracking_error_mean_m"]), uf.number(r["max_rel_violation"])
        if e is not None and v is not None:
            by_pair.setdefault(r["pair_id"], {})[r["variant"]] = (v, e)
    best, score = None, None
    names = [v[0] for v in variants]
    for pair, vals in by_pair.items():
        if not all(n in vals for n in names):
            continue
        if not all(os.path.exists(traj_file(run, k, pair, "tracking")) for k in range(len(names))):
            continue
        viol = [vals[n][0] for n in names]
        err = [vals[n][1] for n in names]
        s = (max(viol) - min(viol), max(err) - min(err))
        if score is None or s > score:
            best, score = pair, s
    return best


def plot_profiles(run, variants, pair, lim, out):
    rows = [("vx", "v_x [m/s]", lim["vx"], False), ("ax", "a_x [m/s²]", lim["ax"], True),
            ("ay", "a_y [m/s²]", lim["ay"], True), ("kappa", "κ [1/m]", lim["kappa"], True),
            ("cos_xi", "cos ξ [-]", lim["cos_xi"], False)]
    data = [(name, uf.read_columns(traj_file(run, k, pair))) for k, (name, _) in enumerate(variants[:4])
            if os.path.exists(traj_file(run, k, pair))]
    if not data:
        return []
    fig, axes = plt.subplots(len(rows), len(data), figsize=(5.2 * len(data), 10), sharex="col", sharey="row",
                             squeeze=False)
    for c, (name, t) in enumerate(data):
        for r, (key, label, bound, symmetric) in enumerate(rows):
            ax = axes[r][c]
            ax.plot(t["t"], t[key], lw=1.2, color="tab:blue")
            ax.axhline(bound, color="tab:red", ls="--", lw=1)
            if symmetric:
                ax.axhline(-bound, color="tab:red", ls="--", lw=1)
            ax.grid(alpha=0.3)
            if c == 0:
                ax.set_ylabel(label)
        axes[0][c].set_title(f"{name}, pair {pair}", fontsize=10)
        axes[-1][c].set_xlabel("t [s]")
    axes[0][0].plot([], [], color="tab:red", ls="--", label="limit (terrain frame, gravity included)")
    axes[0][0].legend(loc="lower right", fontsize=8)
    fig.suptitle("Body-frame quantities on the terrain (full model), per variant", fontsize=11, y=0.995)
    fig.tight_layout()
    return save(fig, out, f"pair_{pair}_profiles")


def plot_tracking(run, variants, pair, out):
    fig, (axp, axe) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1, 1.3]})
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    any_ = False
    for k, (name, _) in enumerate(variants[:4]):
        tp, tt = traj_file(run, k, pair), traj_file(run, k, pair, "tracking")
        if not (os.path.exists(tp) and os.path.exists(tt)):
            continue
        any_ = True
        ref, drv = uf.read_columns(tp), uf.read_columns(tt)
        axp.plot(ref["x"], ref["y"], color=colors[k], lw=2.2, alpha=0.45, label=f"{name}: planned")
        axp.plot(drv["x"], drv["y"], color=colors[k], lw=1, ls="--", label=f"{name}: driven")
        axe.plot(drv["t"], 1000 * drv["error"], color=colors[k], lw=1.2,
                 label=f"{name}: mean {1000 * drv['error'].mean():.1f} mm")
    if not any_:
        plt.close(fig)
        return []
    axp.set_xlabel("x [m]")
    axp.set_ylabel("y [m]")
    axp.set_aspect("equal", adjustable="datalim")
    axp.legend(fontsize=8)
    axp.set_title(f"pair {pair}: planned and driven rear-axle path", fontsize=10)
    axe.set_xlabel("t [s]")
    axe.set_ylabel("tracking error [mm]")
    axe.grid(alpha=0.3)
    axe.legend(fontsize=8)
    axe.set_title("time-indexed error (100 Hz, includes 1 s after the end)", fontsize=10)
    return save(fig, out, f"pair_{pair}_tracking")


def plot_distributions(rows, variants, out):
    names = [v[0] for v in variants]
    panels = [("plan_ms", "planning time [ms]", True, 1.0), ("kappa_mean", "mean |κ| [1/m]", True, 1.0),
              ("tracking_error_mean_m", "mean tracking error [mm]", False, 1000.0)]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    fig.subplots_adjust(wspace=0.32)
    for ax, (col, label, ok_only, scale) in zip(axes, panels):
        series = []
        for n in names:
            vals = [uf.number(r[col]) for r in rows if r["variant"] == n and (r["status"] == "ok" or not ok_only)]
            series.append([scale * v for v in vals if v is not None] or [np.nan])
        ax.boxplot(series, labels=names, showfliers=True)
        ax.set_ylabel(label)
        ax.set_title(label.split(" [")[0] + (" (ok pairs)" if ok_only else " (tracked pairs)"), fontsize=10)
        ax.grid(alpha=0.3, axis="y")
        finite = [v for s_ in series for v in s_ if np.isfinite(v) and v > 0]
        if finite and max(finite) / min(finite) > 50:
            ax.set_yscale("log")
        if len(names) > 3:
            ax.tick_params(axis="x", rotation=30)
    return save(fig, out, "distributions")


def plot_sweep(summary, variants, out):
    keys = {tuple(sorted(s.keys())) for _, s in variants}
    if len(variants) < 2 or len(keys) != 1 or len(next(iter(keys))) != 1:
        return []
    key = next(iter(keys))[0]
    try:
        xs = [float(s[key]) for _, s in variants]
    except ValueError:
        return []
    by_name = {r["variant"]: r for r in summary}
    panels = [("success_rate", "success rate [-]"), ("plan_ms_mean", "mean planning time [ms]"),
              ("kappa_mean", "mean |κ| [1/m]"), ("tracking_error_mean_m", "mean tracking error [m]")]
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6))
    for ax, (col, label) in zip(axes, panels):
        ys = [uf.number(by_name[n][col]) if n in by_name else None for n, _ in variants]
        ax.plot(xs, [np.nan if y is None else y for y in ys], "o-")
        ax.set_xlabel(key)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    return save(fig, out, "sweep_" + key.replace(".", "_"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--pair", type=int, default=None, help="pair for the profile and tracking figures")
    ap.add_argument("--out", default=None, help="figure folder (default RESULTS/figures)")
    ap.add_argument("--max-trajectories", type=int, default=15, help="pairs drawn in the top view (first N)")
    a = ap.parse_args()
    run = a.results
    for f in ("runs.csv", "summary.csv", "variants.yaml", "config.yaml", "pairs.csv"):
        if not os.path.exists(os.path.join(run, f)):
            sys.exit(f"plot_run.py: {run}: not a results folder (no {f})")
    out = a.out or os.path.join(run, "figures")
    os.makedirs(out, exist_ok=True)
    rows = uf.read_csv(os.path.join(run, "runs.csv"))
    summary = uf.read_csv(os.path.join(run, "summary.csv"))
    variants = uf.read_variants(os.path.join(run, "variants.yaml"))
    pairs = uf.read_csv(os.path.join(run, "pairs.csv"))
    lim = uf.limits(uf.read_config(os.path.join(run, "config.yaml")))
    made = plot_distributions(rows, variants, out) + plot_sweep(summary, variants, out)
    if os.path.exists(os.path.join(run, "map.ply")) and os.path.isdir(os.path.join(run, "trajectories")):
        made += plot_trajectories(run, variants, pairs, lim, out, a.max_trajectories)
        pair = choose_pair(run, variants, rows, a.pair)
        if pair is not None:
            made += plot_profiles(run, variants, pair, lim, out)
            made += plot_tracking(run, variants, pair, out)
    else:
        print("plot_run.py: no map.ply/trajectories/ (run uneven bench with --save-trajectories): "
              "only the distributions are drawn", file=sys.stderr)
    return 0 if made else 1


if __name__ == "__main__":
    sys.exit(main())
