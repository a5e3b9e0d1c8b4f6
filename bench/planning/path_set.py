#!/usr/bin/env python3
"""Re-solves the solution paths of a `dvr eval` report with push_bench, one scene at a time.

Each solved run of the chosen strategy (at least --min-length actions; --one-path: only runs whose
first path NLP was the solution, so that the report's path seconds are that one NLP's) is solved
again at the path level with a planner configuration, with a fresh evaluator. The verdict, the
path's Ipopt iterations and seconds, and the path start's key solve (BoundOptions::
path_start_key_collisions) go to OUT.json, written after every scene under a temporary name and
renamed, so a killed run resumes where it stopped. Two builds or two configurations compare by
running this twice into two files and then `path_set.py --compare A.json B.json`. With
--between-slices N each feasible path's motion between its slices is checked at N - 1 points per
interval (push_bench --between-slices): the records count the interval-pair points closer than
the margin and those below 0 (a body through another), and --compare prints the paths with any.

  bench/planning/path_set.py REPORT_DIR OUT.json [--config PLANNER.yaml] [--min-length 3]
                             [--one-path] [--limit N] [--strategy guided] [--bench PUSH_BENCH]
                             [--between-slices N]
  bench/planning/path_set.py --compare A.json B.json [C.json ...]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

PATH_LINE = re.compile(r"\] path (.*): (\S+), (\d+) iterations, ([0-9.]+) s")
BETWEEN_LINE = re.compile(r"between slices \((\d+) substeps\): (\d+) below the margin, (\d+) below 0"
                          r"(?:; closest (\S+) m, (\S+) at slice (\S+))?")
START_LINE = re.compile(r"path start: keys with collision rows (\S+), (\d+) iterations, ([0-9.]+) s")


def solve(args):
    with open(os.path.join(args.report, "report.json")) as f:
        report = json.load(f)
    runs = [r for r in report["runs"]
            if r["strategy"] == args.strategy and r["solved"] and r["length"] >= args.min_length]
    if args.one_path:
        runs = [r for r in runs if r["nlps"]["path"] == 1]
    if args.limit:
        runs = runs[:args.limit]
    done = {}
    if os.path.exists(args.out):
        with open(args.out) as f:
            done = json.load(f)
    for i, run in enumerate(runs):
        if run["scene"] in done:
            continue
        scene = os.path.join(args.report, "scenes", run["scene"] + ".yaml")
        cmd = [args.bench, scene, "--sequence", ";".join(run["sequence"]), "--backends", "domain",
               "--log-level", "debug"]
        if args.config:
            cmd += ["--config", args.config]
        if args.between_slices:
            cmd += ["--between-slices", str(args.between_slices)]
        p = subprocess.run(cmd, capture_output=True, text=True)
        lines = (p.stdout + p.stderr).splitlines()
        paths = [m for m in map(PATH_LINE.search, lines) if m]
        if p.returncode != 0 or not paths:
            sys.exit(f"path_set.py: {scene}: push_bench failed (exit {p.returncode}): {p.stderr.strip()[:300]}")
        starts = [m for m in map(START_LINE.search, lines) if m]
        reported = run.get("nlp_seconds", {})
        between = [m for m in map(BETWEEN_LINE.search, lines) if m]
        done[run["scene"]] = {
            "length": run["length"],
            "verdict": paths[-1].group(2),
            "iterations": int(paths[-1].group(3)),
            "seconds": float(paths[-1].group(4)),
            "start": [{"verdict": m.group(1), "iterations": int(m.group(2)), "seconds": float(m.group(3))}
                      for m in starts],
            "report_path_seconds": reported.get("path") if args.one_path else None,
        }
        if between:
            b = between[-1]
            done[run["scene"]]["between"] = {"substeps": int(b.group(1)), "below_margin": int(b.group(2)),
                                             "below_0": int(b.group(3)),
                                             "closest": float(b.group(4)) if b.group(4) else None,
                                             "pair": b.group(5), "at": float(b.group(6)) if b.group(6) else None}
        with open(args.out + ".tmp", "w") as f:
            json.dump(done, f, indent=1)
        os.replace(args.out + ".tmp", args.out)
        print(f"[{i + 1}/{len(runs)}] {run['scene']}: {paths[-1].group(2)}, {paths[-1].group(3)} iterations, "
              f"{float(paths[-1].group(4)):.2f} s", flush=True)


def compare(files):
    sets = []
    for name in files:
        with open(name) as f:
            sets.append(json.load(f))
    common = sorted(set.intersection(*(set(s) for s in sets)))
    if not common:
        sys.exit("path_set.py: the files share no scene")
    print(f"{len(common)} paths in all files")
    print(f"{'file':32s} {'sum s':>8s} {'median s':>9s} {'start s':>8s} {'> 10 s':>6s} {'through':>7s}  not feasible")
    for name, s in zip(files, sets):
        seconds = [s[k]["seconds"] for k in common]
        start = sum(sum(x["seconds"] for x in s[k]["start"]) for k in common)
        lost = [k for k in common if s[k]["verdict"] != "feasible"]
        checked = [k for k in common if "between" in s[k]]
        through = f"{sum(s[k]['between']['below_0'] > 0 for k in checked)}" if checked else "-"
        print(f"{os.path.basename(name):32s} {sum(seconds):8.1f} {statistics.median(seconds):9.2f} {start:8.1f} "
              f"{sum(x > 10 for x in seconds):6d} {through:>7s}  {' '.join(lost) if lost else '-'}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report", nargs="?", help="dvr eval report folder (report.json, scenes/)")
    ap.add_argument("out", nargs="?", help="results JSON (resumed when it exists)")
    ap.add_argument("--config", help="planner configuration (default: the scene's domain's)")
    ap.add_argument("--min-length", type=int, default=3)
    ap.add_argument("--one-path", action="store_true")
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--strategy", default="guided")
    ap.add_argument("--bench", default="build/bench/planning/push_bench")
    ap.add_argument("--between-slices", type=int, default=0, metavar="N")
    ap.add_argument("--compare", nargs="+", metavar="JSON")
    args = ap.parse_args()
    if args.compare:
        compare(args.compare)
    elif args.report and args.out:
        solve(args)
    else:
        ap.error("give REPORT_DIR OUT.json, or --compare A.json B.json")


if __name__ == "__main__":
    main()
