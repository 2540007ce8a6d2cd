#!/usr/bin/env python3
"""Mapping benchmark (issue 3): construction, cache load and peak memory on the shared clouds.

Runs `uneven map` as a user would, REPEAT times per scene, and prints the medians:
  construction  wall time of an `uneven map --rebuild` process (load, preprocess, hash, build, write)
  build         the construction step alone, as the tool reports it
  load          cache validation and loading, as the tool reports it
  load process  wall time of a whole `uneven map` process on a valid cache
  max RSS       peak resident memory of the process (GNU time)
Usage: scripts/bench_mapping.py [--repeat N] [--jobs N] [SCENARIO.yaml ...]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "MAXRSS %M"] + cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    rss_kb = int(re.search(r"MAXRSS (\d+)", p.stderr).group(1))
    return wall, rss_kb / 1024.0, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=0)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "uneven"))
    ap.add_argument("scenarios", nargs="*",
                    default=[os.path.join(ROOT, "scenes", "mountain.yaml"), os.path.join(ROOT, "scenes", "desert.yaml")])
    a = ap.parse_args()
    print(f"{'scene':<10} {'construction s':>14} {'build s':>8} {'write s':>8} {'load s':>8} "
          f"{'load process s':>14} {'max RSS build MB':>16} {'max RSS load MB':>15}")
    with tempfile.TemporaryDirectory() as tmp:
        for sc in a.scenarios:
            cache = os.path.join(tmp, os.path.basename(sc) + ".map")
            base = [a.binary, "map", "--terrain", sc, "--cache", cache, "--jobs", str(a.jobs), "--quiet"]
            cons, build, write, rss_b, load, lproc, rss_l = [], [], [], [], [], [], []
            for _ in range(a.repeat):
                wall, rss, out = run(base + ["--rebuild"])
                cons.append(wall); rss_b.append(rss)
                m = re.search(r"built\s+([\d.]+) s on \d+ threads, cache written in ([\d.]+) s", out)
                build.append(float(m.group(1))); write.append(float(m.group(2)))
                wall, rss, out = run(base)
                lproc.append(wall); rss_l.append(rss)
                load.append(float(re.search(r"loaded in ([\d.]+) s", out).group(1)))
            med = statistics.median
            name = os.path.splitext(os.path.basename(sc))[0]
            print(f"{name:<10} {med(cons):>14.3f} {med(build):>8.3f} {med(write):>8.3f} {med(load):>8.3f} "
                  f"{med(lproc):>14.3f} {max(rss_b):>16.1f} {max(rss_l):>15.1f}")


if __name__ == "__main__":
    main()
