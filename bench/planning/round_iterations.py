#!/usr/bin/env python3
"""Ipopt's iterations and CPU seconds per solve of each path's collision rounds.

Solves the solution paths of a `dvr eval` report again with push_bench (like path_set.py) and
reads Ipopt's own summary of every solve of the path (the solves with the most variables: the
first solve, then one per collision round). CONFIG must print it: `print_level: 5` in the first
path attempt's options. Prints per path the iterations, rows and CPU seconds of each solve, and
the totals per solve index.

  bench/planning/round_iterations.py REPORT_DIR CONFIG [--limit N] [--min-length 4] [--strategy guided]
"""
import argparse
import json
import os
import re
import subprocess

PATH_LINE = re.compile(r"\] path \(.*: (\S+), (\d+) iterations, ([0-9.]+) s")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report")
    ap.add_argument("config")
    ap.add_argument("--limit", type=int, default=15)
    ap.add_argument("--min-length", type=int, default=4)
    ap.add_argument("--strategy", default="guided")
    ap.add_argument("--bench", default="build/bench/planning/push_bench")
    args = ap.parse_args()
    with open(os.path.join(args.report, "report.json")) as f:
        runs = [r for r in json.load(f)["runs"]
                if r["strategy"] == args.strategy and r["solved"] and r["length"] >= args.min_length]
    iterations, seconds = {}, {}
    for run in runs[:args.limit]:
        scene = os.path.join(args.report, "scenes", run["scene"] + ".yaml")
        p = subprocess.run([args.bench, scene, "--sequence", ";".join(run["sequence"]), "--backends", "domain",
                            "--config", args.config, "--log-level", "debug"], capture_output=True, text=True)
        out = p.stdout + p.stderr
        blocks = out.split("This is Ipopt")[1:]
        if p.returncode != 0 or not blocks:
            raise SystemExit(f"{scene}: push_bench failed or printed no Ipopt summary (print_level 5 in {args.config}?)")
        size = [int(re.search(r"Total number of variables\.+:\s+(\d+)", b).group(1)) for b in blocks]
        path = [b for b, n in zip(blocks, size) if n == max(size)]
        its = [int(re.search(r"Number of Iterations\.+: (\d+)", b).group(1)) for b in path]
        rows = [int(re.search(r"Total number of inequality constraints\.+:\s+(\d+)", b).group(1)) for b in path]
        cpu = [float(re.search(r"IPOPT \(w/o function evaluations\)\s+=\s+([0-9.]+)", b).group(1)) +
               float(re.search(r"NLP function evaluations\s+=\s+([0-9.]+)", b).group(1)) for b in path]
        verdict = PATH_LINE.search(out)
        print(f"{run['scene']} {run['length']} {verdict.group(1) if verdict else '?'}: iterations {its}, "
              f"inequality rows {rows}, CPU s {[round(c, 2) for c in cpu]}", flush=True)
        for i, (a, c) in enumerate(zip(its, cpu)):
            iterations[i] = iterations.get(i, 0) + a
            seconds[i] = seconds.get(i, 0.0) + c
    for i in sorted(iterations):
        print(f"solve {i + 1}: {iterations[i]} iterations, {seconds[i]:.1f} s of Ipopt CPU")


if __name__ == "__main__":
    main()
