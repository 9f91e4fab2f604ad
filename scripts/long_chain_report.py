#!/usr/bin/python3
"""Runs the long-chain benchmarks (bench/bench_long_chains.cpp) and writes the figures and tables of
docs/performance.md, "Long chains" and "The small-error methods".

Usage: /usr/bin/python3 scripts/long_chain_report.py [--bench build/bench/kinerr_bench]
           [--out out/long-chains] [--images docs/images] [--repetitions 3] [--skip-breakdown]

Writes OUT/bench.json (Google Benchmark JSON), OUT/tables.md, IMAGES/long-chain-scaling.png and
IMAGES/gaussian-breakdown.png. Times are CPU times (min over repetitions); on a shared machine
they are the better figure than wall times.
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCALING = "BM_LongChain|BM_RunPowers|BM_MonteCarloMatchedAccuracy"
BREAKDOWN = "BM_GaussianBreakdown"


def run(bench, pattern, repetitions):
    args = [bench, f"--benchmark_filter={pattern}", "--benchmark_format=json"]
    if repetitions > 1:
        args.append(f"--benchmark_repetitions={repetitions}")
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["benchmarks"]


def best(benchmarks):
    """Per run name, the iteration with the least CPU time."""
    by_name = {}
    for b in benchmarks:
        if b.get("run_type") == "aggregate":
            continue
        name = b["run_name"]
        if name not in by_name or b["cpu_time"] < by_name[name]["cpu_time"]:
            by_name[name] = b
    return by_name


def ms(b):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["cpu_time"] * scale, b["real_time"] * scale


def arg(name, key):
    for part in name.split("/"):
        if part.startswith(key + ":"):
            return int(part.split(":")[1])
    return None


def series(results, prefix, key, extra=None):
    rows = []
    for name, b in results.items():
        if not name.startswith(prefix + "/"):
            continue
        if extra and any(arg(name, k) != v for k, v in extra.items()):
            continue
        rows.append((arg(name, key), b))
    return sorted(rows, key=lambda r: r[0])


def scaling_tables(results):
    lines = ["| links | M | p nodes | CPU time, 1 thread | wall time, 2 threads |", "|---|---|---|---|---|"]
    two = {arg(n, "links"): ms(b)[1] for n, b in results.items()
           if n.startswith("BM_LongChainPositionRow/") and arg(n, "threads") == 2}
    for links, b in series(results, "BM_LongChainPositionRow", "links", {"threads": 1}):
        wall2 = f"{two[links]:.1f} ms" if links in two else "-"
        lines.append(f"| {links} | {int(b['M'])} | {int(b['nodes'])} | {ms(b)[0]:.1f} ms | {wall2} |")
    out = ["\n".join(lines)]
    for prefix, key, title in [("BM_LongChainBandLimit", "M", "band limit M"),
                               ("BM_LongChainPSamples", "nodes", "p nodes (requested)"),
                               ("BM_LongChainGrid", "count", "grid count (count x count)")]:
        rows = series(results, prefix, key)
        out.append(f"| {title} | " + " | ".join(str(k) for k, _ in rows) + " |\n|---|" + "---|" * len(rows) +
                   "\n| CPU time | " + " | ".join(f"{ms(b)[0]:.1f} ms" for _, b in rows) + " |")
    rows = []
    for name, b in sorted(results.items()):
        if name.startswith("BM_RunPowers"):
            rows.append(f"| `{name}` | {ms(b)[0]:.1f} ms |")
    out.append("| benchmark | CPU time |\n|---|---|\n" + "\n".join(rows))
    refs = []
    for name, b in sorted(results.items()):
        if name.startswith("BM_LongChainMonteCarlo/"):
            refs.append(f"| Monte Carlo, {arg(name, 'links')} links | {b['items_per_second']:.3g} samples/s |")
        if name.startswith("BM_LongChainBruteForce/"):
            refs.append(f"| brute force (K = 16), {arg(name, 'links')} links | {b['items_per_second']:.3g} poses/s |")
        if name.startswith("BM_MonteCarloMatchedAccuracy/"):
            refs.append(f"| Monte Carlo samples for L1 = 1e-2 / 1e-3, {arg(name, 'links')} links | "
                        f"{b['samples_l1_1e-2']:.3g} / {b['samples_l1_1e-3']:.3g} |")
        if name.startswith("BM_LongChainEndToEnd/"):
            refs.append(f"| Fourier end to end (resolution, plan, product, 200 x 360 polar grid), "
                        f"{arg(name, 'links')} links | {ms(b)[0]:.1f} ms |")
        if name.startswith("BM_LongChainGaussian/"):
            order = "second" if arg(name, "second_order") else "first"
            refs.append(f"| Gaussian {order} order, 100 links, 100 x 100 grid | {ms(b)[0]:.1f} ms |")
    out.append("| reference | cost |\n|---|---|\n" + "\n".join(refs))
    return "\n\n".join(out)


def scaling_figure(results, path):
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6))
    panels = [("BM_LongChainPositionRow", "links", {"threads": 1}, "links (M, nodes from choose_resolution)"),
              ("BM_LongChainBandLimit", "M", None, "band limit M (100 links)"),
              ("BM_LongChainPSamples", "nodes", None, "p nodes (100 links)"),
              ("BM_LongChainGrid", "count", None, "grid count per axis (100 links)")]
    for ax, (prefix, key, extra, label) in zip(axes, panels):
        rows = series(results, prefix, key, extra)
        ax.loglog([k for k, _ in rows], [ms(b)[0] for _, b in rows], "o-", color="C0")
        ax.set_xlabel(label)
        ax.set_ylabel("CPU time [ms]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].axhline(50, color="C3", ls="--", lw=1)
    axes[0].axhline(500, color="C3", ls=":", lw=1)
    fig.suptitle("kinerr long chains: position row of the spectrum, one thread")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def breakdown_table(results):
    lines = []
    for arm, title in [(0, "paper's arm (3 unit links at 30°), joint standard deviation"),
                       (1, "100 links (1.8° each), end-orientation standard deviation")]:
        rows = series(results, "BM_GaussianBreakdown", "sd_deg", {"arm": arm})
        lines.append(f"{title}:\n")
        lines.append("| sd [deg] | L1(1st order, Fourier) | L1(2nd order, Fourier) | L1(1st, MC) | L1(2nd, MC) |"
                     " L1(Fourier, MC) |\n|---|---|---|---|---|---|")
        for sd, b in rows:
            lines.append(f"| {sd} | {b['l1_first_fourier']:.3f} | {b['l1_second_fourier']:.3f} | "
                         f"{b['l1_first_mc']:.3f} | {b['l1_second_mc']:.3f} | {b['l1_fourier_mc']:.3f} |")
        lines.append("")
    return "\n".join(lines)


def breakdown_figure(results, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, arm, title, xlabel in [(axes[0], 0, "3 unit links at 30°", "joint standard deviation [deg]"),
                                   (axes[1], 1, "100 links of 1 cm", "end-orientation standard deviation [deg]")]:
        rows = series(results, "BM_GaussianBreakdown", "sd_deg", {"arm": arm})
        sd = [k for k, _ in rows]
        ax.plot(sd, [b["l1_first_fourier"] for _, b in rows], "o-", label="Gaussian, first order")
        ax.plot(sd, [b["l1_second_fourier"] for _, b in rows], "s-", label="Gaussian, second order")
        ax.plot(sd, [b["l1_fourier_mc"] for _, b in rows], "k:", label="Fourier vs Monte Carlo (1e7)")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("L1 distance to the Fourier density")
        ax.set_title(title)
        ax.set_ylim(0, 2)
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle("Where the small-error Gaussian breaks down (L1 = 2 is total disagreement)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", default="build/bench/kinerr_bench")
    parser.add_argument("--out", default="out/long-chains")
    parser.add_argument("--images", default="docs/images")
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--skip-breakdown", action="store_true")
    args = parser.parse_args()
    if not os.path.exists(args.bench):
        sys.exit(f"{args.bench} not found: build with -DKINERR_BUILD_BENCHMARKS=ON")
    os.makedirs(args.out, exist_ok=True)
    benchmarks = run(args.bench, SCALING, args.repetitions)
    if not args.skip_breakdown:
        benchmarks += run(args.bench, BREAKDOWN, 1)
    with open(os.path.join(args.out, "bench.json"), "w") as f:
        json.dump(benchmarks, f, indent=1)
    results = best(benchmarks)
    tables = scaling_tables(results)
    scaling_figure(results, os.path.join(args.images, "long-chain-scaling.png"))
    if not args.skip_breakdown:
        tables += "\n\n" + breakdown_table(results)
        breakdown_figure(results, os.path.join(args.images, "gaussian-breakdown.png"))
    with open(os.path.join(args.out, "tables.md"), "w") as f:
        f.write(tables + "\n")
    print(tables)


if __name__ == "__main__":
    main()
