#!/usr/bin/env python3
"""Before/after benchmark of the planner: two bench_planner binaries (or one binary with two sets
of --set overrides) run in interleaved blocks on the same scenes, seeds and pairs, so that both
see the same machine. Prints, per scene and side, the success over pairs with standable
endpoints (summed over the seeds), the medians over the runs of the plan-time mean / median / p95
and of the front- and back-end means over ok pairs, the front end's time as a share of the back
end's in the same run (when the back end is the same code on both sides, that share cancels the
machine's drift), the front-end mean over every seed's ok pairs (first run only: its tail
depends on the seed), mean evaluations, kappa and duration, the no_path rows over all seeds
with the median time they took (first run), and how many rows differ in a non-timing field
between the two sides.

Usage: compare_builds.py BIN_A BIN_B [--runs 3] [--pairs 200] [--scenes mountain,desert]
                         [--seeds 1] [--pool] [--set-a K=V ...] [--set-b K=V ...] [--set K=V ...]
  BIN_B may equal BIN_A (then --set-a / --set-b make the difference). Seeds: a list like 1,2,3
  (frontend.seed); the timings come from the first seed, the statuses from all of them. With
  --pool every run covers every seed and the timings are over the ok rows of all seeds at once
  (seeds x pairs rows per run: a steadier mean and p95 than one seed's, at seeds times the time).
  Run from the repository root (the scenes are scenes/SCENE.yaml)."""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile

TIMING = {"front_end_ms", "back_end_ms", "plan_ms"}
NOT_STANDABLE = {"invalid_start", "invalid_goal"}


def run(binary, scene, pairs, seed, sets, out):
    cmd = [binary, f"scenes/{scene}.yaml", "--pairs", str(pairs), "--csv", out,
           "--set", f"frontend.seed={seed}"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out, newline="") as f:
        return list(csv.DictReader(f))


def p95(values):
    """The linear-interpolated quantile of CONTRACT.md section 7 (core/stats.hpp quantile_of)."""
    values = sorted(values)
    if not values:
        return float("nan")
    pos = 0.95 * (len(values) - 1)
    i = int(pos)
    f = pos - i
    return values[i] * (1 - f) + values[i + 1] * f if i + 1 < len(values) else values[i]


def timings(rows):
    ok = [r for r in rows if r["status"] == "ok"]
    plan = [float(r["plan_ms"]) for r in ok]
    front = statistics.mean(float(r["front_end_ms"]) for r in ok)
    back = statistics.mean(float(r["back_end_ms"]) for r in ok)
    return {"mean": statistics.mean(plan), "median": statistics.median(plan), "p95": p95(plan),
            "front": front, "back": back, "ratio": front / back}


def quality(rows):
    ok = [r for r in rows if r["status"] == "ok"]
    return {k: statistics.mean(float(r[c]) for r in ok)
            for k, c in (("evaluations", "evaluations"), ("kappa", "kappa_mean"),
                         ("duration", "duration_s"))}


def no_path(rows):
    """'count (median front-end ms)' of the no_path rows, '0' without any."""
    ms = [float(r["front_end_ms"]) for r in rows if r["status"] == "no_path"]
    return f"{len(ms)} ({statistics.median(ms):.0f} ms)" if ms else "0"


def differing(a, b):
    by_id = {r["pair_id"]: r for r in b}
    return sum(1 for r in a if any(r[k] != by_id[r["pair_id"]][k] for k in r if k not in TIMING))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin_a")
    ap.add_argument("bin_b")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--pairs", type=int, default=200)
    ap.add_argument("--scenes", default="mountain,desert")
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--pool", action="store_true",
                    help="timings over every seed's ok rows (each run covers every seed)")
    ap.add_argument("--set", dest="common", action="append", default=[])
    ap.add_argument("--set-a", action="append", default=[])
    ap.add_argument("--set-b", action="append", default=[])
    args = ap.parse_args()
    scenes = args.scenes.split(",")
    seeds = [int(s) for s in args.seeds.split(",")]
    sides = {"A": (args.bin_a, args.common + args.set_a), "B": (args.bin_b, args.common + args.set_b)}
    with tempfile.TemporaryDirectory() as tmp:
        first = {}   # (side, scene, seed) -> rows of the first run
        times = {}   # (side, scene) -> per-run timings of the first seed
        timed = seeds if args.pool else seeds[:1]
        for r in range(args.runs):
            for side, (binary, sets) in sides.items():
                for scene in scenes:
                    pooled = []
                    for seed in (seeds if r == 0 else timed):
                        rows = run(binary, scene, args.pairs, seed, sets,
                                   os.path.join(tmp, f"{side}-{scene}-{seed}-{r}.csv"))
                        if r == 0:
                            first[(side, scene, seed)] = rows
                        if seed in timed:
                            pooled += rows
                    times.setdefault((side, scene), []).append(timings(pooled))
                print(f"run {r + 1}/{args.runs} of side {side} done", file=sys.stderr)
    print(f"A: {args.bin_a} {' '.join(sides['A'][1])}\nB: {args.bin_b} {' '.join(sides['B'][1])}")
    which = f"seeds {args.seeds} pooled" if args.pool else f"seed {seeds[0]}"
    print(f"{args.pairs} pairs, seeds {args.seeds} (statuses), timings: medians over {args.runs} "
          f"interleaved runs of {which}, ok pairs\n")
    print("| scene | side | ok / standable | plan ms mean / median / p95 | front / back ms | "
          "front / back | front ms, all seeds | evaluations | kappa | duration s | "
          "no_path (median) | rows differing from A |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for scene in scenes:
        for side in sides:
            rows = [row for seed in seeds for row in first[(side, scene, seed)]]
            ok = sum(1 for row in rows if row["status"] == "ok")
            standable = sum(1 for row in rows if row["status"] not in NOT_STANDABLE)
            t = {k: statistics.median(run_t[k] for run_t in times[(side, scene)])
                 for k in times[(side, scene)][0]}
            q = quality(rows)
            all_seeds = timings(rows)  # the first run's rows of every seed (not interleaved)
            diff = sum(differing(first[("A", scene, s)], first[(side, scene, s)]) for s in seeds)
            print(f"| {scene} | {side} | {ok} / {standable} | {t['mean']:.2f} / {t['median']:.2f} / "
                  f"{t['p95']:.1f} | {t['front']:.2f} / {t['back']:.2f} | {t['ratio']:.3f} | "
                  f"{all_seeds['front']:.2f} | "
                  f"{q['evaluations']:.0f} | {q['kappa']:.4f} | {q['duration']:.3f} | "
                  f"{no_path(rows)} | {diff} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
