#!/usr/bin/python3
"""Figures of the terrain pose mapping (issue 8, the paper's mapping figure), PNG and SVG.

    /usr/bin/python3 scripts/plot_mapping.py SCENARIO.yaml --out DIR [--yaw RAD] [--x X --y Y]
                     [--uneven build/uneven]

Runs `uneven map` on the scenario (the cache is reused): its PLY export at one yaw gives the
height, normals and roughness over the map; `--query` at one position and 128 yaws gives how the
height and the body normal vary with the heading. Without --x/--y the position is a smooth
traversable cell whose height varies most with yaw.
  mapping_yaw   height with the body normals, and roughness sigma with the untraversable cells
  mapping_vs_yaw  z, the normal's components and sigma against yaw at the position
"""
import argparse
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import uneven_files as uf  # noqa: E402


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"plot_mapping.py: {' '.join(cmd)} failed:\n{r.stderr}")


def save(fig, out, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=130, bbox_inches="tight")
    plt.close(fig)
    print("figure      ", os.path.join(out, f"{name}.png"))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--out", required=True)
    ap.add_argument("--yaw", type=float, default=0.0)
    ap.add_argument("--x", type=float)
    ap.add_argument("--y", type=float)
    ap.add_argument("--uneven", default=os.path.join(here, "..", "build", "uneven"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        ply = os.path.join(tmp, "map.ply")
        run([a.uneven, "map", "--quiet", "--terrain", a.scenario, "--export-ply", ply, "--yaw", str(a.yaw)])
        g = uf.read_map_ply(ply)
        if a.x is None or a.y is None:
            # A smooth free cell whose height changes most with the heading (the query sits
            # forward_offset ahead of the rear axle): compare with the map at yaw + pi/2.
            ply2 = os.path.join(tmp, "map90.ply")
            run([a.uneven, "map", "--quiet", "--terrain", a.scenario, "--export-ply", ply2, "--yaw",
                 str(a.yaw + np.pi / 2)])
            g2 = uf.read_map_ply(ply2)
            change = np.abs(g["z"] - g2["z"])
            smooth = ((g["traversable"] > 0) & (g2["traversable"] > 0) & (g["unknown"] == 0) & (g2["unknown"] == 0)
                      & (g["sigma"] < 0.02) & (g2["sigma"] < 0.02))
            X, Y = np.meshgrid(g["xs"], g["ys"])
            inner = ((X > g["xs"][0] + 0.5) & (X < g["xs"][-1] - 0.5) & (Y > g["ys"][0] + 0.5)
                     & (Y < g["ys"][-1] - 0.5))
            change[~smooth | ~inner | ~np.isfinite(change)] = -1
            iy, ix = np.unravel_index(np.argmax(change), change.shape)
            a.x, a.y = float(g["xs"][ix]), float(g["ys"][iy])
        yaws = np.linspace(-np.pi, np.pi, 128, endpoint=False)
        poses = os.path.join(tmp, "poses.csv")
        with open(poses, "w") as f:
            f.write("x,y,yaw\n" + "".join(f"{a.x},{a.y},{yw}\n" for yw in yaws))
        values = os.path.join(tmp, "values.csv")
        run([a.uneven, "map", "--quiet", "--terrain", a.scenario, "--query", poses, "--out", values])
        q = uf.read_columns(values)

    xs, ys = g["xs"], g["ys"]
    h = (xs[1] - xs[0]) / 2
    extent = (xs[0] - h, xs[-1] + h, ys[0] - h, ys[-1] + h)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5.4))
    im = a1.imshow(g["z"], origin="lower", extent=extent, cmap="gist_earth")
    step = max(1, len(xs) // 25)
    X, Y = np.meshgrid(xs[::step], ys[::step])
    a1.quiver(X, Y, g["nx"][::step, ::step], g["ny"][::step, ::step], color="black", scale=4, width=0.003)
    a1.plot(a.x, a.y, "o", ms=8, mfc="none", mec="red", mew=2, label="position of the yaw figure")
    a1.legend(loc="upper left", fontsize=8)
    a1.set_title(f"height and body normal (x, y components) at yaw {a.yaw:.2f} rad", fontsize=10)
    fig.colorbar(im, ax=a1, label="z [m]", shrink=0.85)
    im2 = a2.imshow(np.clip(g["sigma"], 0, None), origin="lower", extent=extent, cmap="magma",
                    vmin=0, vmax=np.nanpercentile(g["sigma"], 99))
    a2.contour(xs, ys, g["traversable"], levels=[0.5], colors="cyan", linewidths=0.8)
    a2.set_title("roughness σ; cyan: border of the traversable cells", fontsize=10)
    fig.colorbar(im2, ax=a2, label="σ [-]", shrink=0.85)
    for ax in (a1, a2):
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal")
    save(fig, a.out, "mapping_yaw")

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    axes[0].plot(q["yaw"], q["z"], color="tab:brown")
    axes[0].set_ylabel("z [m]")
    for comp, c in (("zb_x", "tab:red"), ("zb_y", "tab:green"), ("zb_z", "tab:blue")):
        axes[1].plot(q["yaw"], q[comp], color=c, label=comp.replace("zb_", "z_b,"))
    axes[1].set_ylabel("body normal z_b [-]")
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    axes[2].plot(q["yaw"], q["sigma"], color="black")
    axes[2].set_ylabel("σ [-]")
    axes[2].set_xlabel("yaw [rad]")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title(f"mapping at (x, y) = ({a.x:.3f}, {a.y:.3f}) m against the heading", fontsize=10)
    save(fig, a.out, "mapping_vs_yaw")
    return 0


if __name__ == "__main__":
    sys.exit(main())
