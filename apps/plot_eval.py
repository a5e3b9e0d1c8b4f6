#!/usr/bin/env python3
# Plots of a `dvr eval` report: reads REPORT_DIR/report.json and writes PNG figures into
# REPORT_DIR/plots/, plus plots.json with the numbers each figure shows (tests compare them with
# the run records). `dvr eval` writes this script next to its report and runs it; run it again
# by hand to re-plot: python3 REPORT_DIR/plot_eval.py REPORT_DIR
#
# Figures (each only when the report has the data for it):
#   nlps_per_length.png    path NLPs and NLPs of all levels to the solution, per solution length
#   time_per_length.png    total planning time per solution length
#   speedup_per_length.png time of the reference strategy (multibound) / time of each other one
#   failures.png           scenes without a plan: time budget spent, search exhausted, or gave up
#   objects.png            solved share and time per number of objects (eval --objects LOW..HIGH)
#   shapes.png             path NLPs per length per shape group (pushing: the target's shape;
#                          pick_place: the shapes present, e.g. box+cylinder)
#   cost_ratio.png         the cost strategy's plan cost / the best cost any strategy found
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REFERENCE = "multibound"
LEVELS = ("pose", "sequence", "path")


def load(report_dir):
    path = os.path.join(report_dir, "report.json")
    try:
        with open(path) as f:
            report = json.load(f)
        runs = report["runs"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{path}: cannot read the report ({e})")
    return report, runs


def strategies_of(report, runs):
    present = {r["strategy"] for r in runs}
    ordered = [s for s in report.get("strategies", []) if s in present]
    return ordered + sorted(present - set(ordered))


def save(fig, path):
    # Written under a temporary name and renamed: a killed plot leaves no half-written figure.
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def grouped_boxes(ax, groups, series, ylabel, log=False):
    """Box plots: one cluster per group (x), one box per series within it.

    series: {name: {group: [values]}}; returns nothing, draws into ax."""
    names = list(series)
    width = 0.8 / max(1, len(names))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, name in enumerate(names):
        data, positions = [], []
        for g, group in enumerate(groups):
            values = series[name].get(group, [])
            if values:
                data.append(values)
                positions.append(g - 0.4 + width * (k + 0.5))
        if not data:
            continue
        colour = colours[k % len(colours)]
        ax.boxplot(data, positions=positions, widths=width * 0.9, patch_artist=True, manage_ticks=False,
                   boxprops={"facecolor": colour, "alpha": 0.5, "edgecolor": colour},
                   medianprops={"color": "black"}, flierprops={"markeredgecolor": colour, "markersize": 3})
        ax.plot([], [], color=colour, linewidth=8, alpha=0.5, label=name)  # legend entry
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([str(g) for g in groups])
    ax.set_ylabel(ylabel)
    if log:
        ax.set_yscale("log")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize="small")


def per_length(runs, strategies, value):
    out = {s: {} for s in strategies}
    for r in runs:
        if r["solved"]:
            out[r["strategy"]].setdefault(r["length"], []).append(value(r))
    return out


def lengths_of(series):
    return sorted({length for by_length in series.values() for length in by_length})


def stringify(series):
    """JSON keys are strings: {name: {group: values}} with str(group)."""
    return {name: {str(g): v for g, v in groups.items()} for name, groups in series.items()}


def plot_nlps(runs, strategies, out_dir, numbers):
    path = per_length(runs, strategies, lambda r: r["nlps"]["path"])
    total = per_length(runs, strategies, lambda r: sum(r["nlps"][level] for level in LEVELS))
    lengths = lengths_of(path)
    if not lengths:
        return
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    grouped_boxes(axes[0], lengths, path, "path NLPs solved (count)", log=True)
    axes[0].set_title("Path NLPs to the solution")
    grouped_boxes(axes[1], lengths, total, "NLPs solved, all levels (count)", log=True)
    axes[1].set_title("NLPs of every level (pose, sequence, path) to the solution")
    for ax in axes:
        ax.set_xlabel("solution length (actions)")
    save(fig, os.path.join(out_dir, "nlps_per_length.png"))
    numbers["nlps_per_length"] = {"path": stringify(path), "all_levels": stringify(total)}


def plot_time(runs, strategies, out_dir, numbers):
    time = per_length(runs, strategies, lambda r: r["seconds"])
    lengths = lengths_of(time)
    if not lengths:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    grouped_boxes(ax, lengths, time, "total planning time (s)", log=True)
    ax.set_xlabel("solution length (actions)")
    ax.set_title("Planning time per solution length")
    save(fig, os.path.join(out_dir, "time_per_length.png"))
    numbers["time_per_length"] = stringify(time)


def plot_speedup(runs, strategies, out_dir, numbers):
    reference = {r["scene"]: r for r in runs if r["strategy"] == REFERENCE}
    speedup = {}
    for r in runs:
        ref = reference.get(r["scene"])
        if r["strategy"] == REFERENCE or ref is None or not r["solved"] or not ref["solved"]:
            continue
        if r["length"] != ref["length"]:
            continue  # compared only where both found a plan of the same length
        speedup.setdefault(r["strategy"], {}).setdefault(r["length"], []).append(
            ref["seconds"] / max(r["seconds"], 1e-9))
    if not speedup:
        return
    series = {s: speedup[s] for s in strategies if s in speedup}
    fig, ax = plt.subplots(figsize=(7, 4.5))
    grouped_boxes(ax, lengths_of(series), series, f"speedup over {REFERENCE} (time ratio)", log=True)
    ax.axhline(1.0, color="grey", linewidth=1, linestyle="--")
    ax.set_xlabel("solution length (actions)")
    ax.set_title(f"Speedup over {REFERENCE} (scenes both solved at the same length)")
    save(fig, os.path.join(out_dir, "speedup_per_length.png"))
    numbers["speedup_per_length"] = stringify(series)


def plot_failures(runs, strategies, out_dir, numbers, budget):
    counts = {s: {"scenes": 0, "budget": 0, "no_solution": 0, "gave_up": 0} for s in strategies}
    for r in runs:
        c = counts[r["strategy"]]
        c["scenes"] += 1
        if not r["solved"]:
            c[r["status"] if r["status"] in ("budget", "gave_up") else "no_solution"] += 1
    fig, ax = plt.subplots(figsize=(7, 4.5))
    x = range(len(strategies))
    spent = [counts[s]["budget"] for s in strategies]
    none = [counts[s]["no_solution"] for s in strategies]
    gave = [counts[s]["gave_up"] for s in strategies]
    ax.bar(x, spent, label=f"time budget spent ({budget:g} s)")
    ax.bar(x, none, bottom=spent, label="search exhausted (no plan exists up to the length limit)")
    if any(gave):
        ax.bar(x, gave, bottom=[a + b for a, b in zip(spent, none)],
               label="gave up (an incomplete strategy pruned what it could not prove)")
    for k, s in enumerate(strategies):
        total = spent[k] + none[k] + gave[k]
        ax.annotate(f"{total} of {counts[s]['scenes']}", (k, total), ha="center", va="bottom", fontsize="small")
    ax.set_xticks(list(x))
    ax.set_xticklabels(strategies)
    ax.set_ylabel("scenes without a plan (count)")
    ax.set_title("Scenes not solved")
    # Headroom above the tallest bar for the legend, so that it covers no bar or label.
    tallest = max([spent[k] + none[k] + gave[k] for k in range(len(strategies))] + [1])
    ax.set_ylim(0, tallest * 1.45)
    ax.legend(fontsize="small", loc="upper left")
    save(fig, os.path.join(out_dir, "failures.png"))
    numbers["failures"] = counts


def plot_objects(runs, strategies, out_dir, numbers):
    sizes = sorted({int(r["tags"]["objects"]) for r in runs if "objects" in r.get("tags", {})})
    if len(sizes) < 2:
        return
    solved = {s: {} for s in strategies}
    time = {s: {} for s in strategies}
    for r in runs:
        if "objects" not in r.get("tags", {}):
            continue
        n = int(r["tags"]["objects"])
        total, ok = solved[r["strategy"]].get(n, (0, 0))
        solved[r["strategy"]][n] = (total + 1, ok + (1 if r["solved"] else 0))
        if r["solved"]:
            time[r["strategy"]].setdefault(n, []).append(r["seconds"])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for s in strategies:
        xs = [n for n in sizes if n in solved[s]]
        axes[0].plot(xs, [100.0 * solved[s][n][1] / solved[s][n][0] for n in xs], marker="o", label=s)
    axes[0].set_ylim(0, 105)
    axes[0].set_ylabel("scenes solved (%)")
    axes[0].set_title("Solved share per number of objects")
    grouped_boxes(axes[1], sizes, time, "total planning time of the solved (s)", log=True)
    axes[1].set_title("Planning time per number of objects")
    for ax in axes:
        ax.set_xlabel("objects in the scene")
    axes[0].set_xticks(sizes)
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    save(fig, os.path.join(out_dir, "objects.png"))
    numbers["objects"] = {"solved": {s: {str(n): list(v) for n, v in by.items()} for s, by in solved.items()},
                          "time": stringify(time)}


def shape_group(run):
    tags = run.get("tags", {})
    if "o1" in tags:  # pushing: the shape of the object pushed to the goal
        return tags["o1"]
    if "shapes" in tags:
        return "+".join(sorted(set(tags["shapes"].split(","))))
    return None


def plot_shapes(runs, strategies, out_dir, numbers):
    groups = sorted({g for g in map(shape_group, runs) if g is not None})
    if len(groups) < 2:
        return
    fig, axes = plt.subplots(1, len(strategies), figsize=(6 * len(strategies), 4.5), squeeze=False)
    shown = {}
    for ax, s in zip(axes[0], strategies):
        series = {g: {} for g in groups}
        for r in runs:
            if r["strategy"] == s and r["solved"] and shape_group(r) is not None:
                series[shape_group(r)].setdefault(r["length"], []).append(r["nlps"]["path"])
        grouped_boxes(ax, lengths_of(series) or [0], series, "path NLPs solved (count)", log=True)
        ax.set_xlabel("solution length (actions)")
        ax.set_title(f"{s}: path NLPs per length and shape")
        shown[s] = stringify(series)
    save(fig, os.path.join(out_dir, "shapes.png"))
    numbers["shapes"] = shown


def plot_cost_ratio(runs, out_dir, numbers):
    best = {}
    for r in runs:
        if r["solved"] and r["cost"] is not None:
            best[r["scene"]] = min(best.get(r["scene"], float("inf")), r["cost"])
    ratio = {}
    for r in runs:
        if r["strategy"] == "cost" and r["solved"] and best.get(r["scene"], 0) > 0:
            ratio.setdefault(r["length"], []).append(r["cost"] / best[r["scene"]])
    if not ratio:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    grouped_boxes(ax, sorted(ratio), {"cost": ratio}, "plan cost / best cost found (ratio)")
    ax.axhline(1.0, color="grey", linewidth=1, linestyle="--")
    ax.set_xlabel("solution length (actions)")
    ax.set_title("Cost variant: its plan's cost relative to the best of all strategies")
    save(fig, os.path.join(out_dir, "cost_ratio.png"))
    numbers["cost_ratio"] = {str(k): v for k, v in ratio.items()}


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_eval.py REPORT_DIR")
    report_dir = sys.argv[1]
    report, runs = load(report_dir)
    out_dir = os.path.join(report_dir, "plots")
    os.makedirs(out_dir, exist_ok=True)
    strategies = strategies_of(report, runs)
    numbers = {}
    if runs:
        plot_nlps(runs, strategies, out_dir, numbers)
        plot_time(runs, strategies, out_dir, numbers)
        plot_speedup(runs, strategies, out_dir, numbers)
        plot_failures(runs, strategies, out_dir, numbers, report.get("time_budget", 0))
        plot_objects(runs, strategies, out_dir, numbers)
        plot_shapes(runs, strategies, out_dir, numbers)
        plot_cost_ratio(runs, out_dir, numbers)
    tmp = os.path.join(out_dir, "plots.json.tmp")
    with open(tmp, "w") as f:
        json.dump(numbers, f, indent=1, sort_keys=True)
    os.replace(tmp, os.path.join(out_dir, "plots.json"))
    print(f"plots: {len(numbers)} figures in {out_dir}")


if __name__ == "__main__":
    main()
