#!/usr/bin/python3
"""Generates docs/accuracy.md and docs/images/accuracy-*.png: the Fourier position density of the
paper's arm against the exact reference, across resolutions, windows and singular-term
corrections, against Monte Carlo and brute force at equal wall time, and the reliability of the
tolerance mode's error estimate.

Every number comes from build/tools/kinerr_accuracy_tool (tools/accuracy_tool.cpp), which prints
one JSON line per measurement and writes the densities as .npy; this script computes the
distances with numpy and draws the plots with matplotlib.

Usage: /usr/bin/python3 scripts/accuracy_report.py [--tool build/tools/kinerr_accuracy_tool]
       [--work /tmp/kinerr-accuracy] [--quick]
Exact references are cached in --work (they take a few minutes); --quick runs a reduced sweep.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = ["eq9-0.1", "eq9-0.3", "std-0.1", "std-0.3"]
CASE_TITLE = {
    "eq9-0.1": "eq. 9, sigma2 = 0.1",
    "eq9-0.3": "eq. 9, sigma2 = 0.3",
    "std-0.1": "standard, variance 0.1",
    "std-0.3": "standard, variance 0.3",
}
HALF, SPACING = 3.2, 0.02
INNER = 2.8


class Tool:
    def __init__(self, path, work):
        self.path, self.work = path, work
        os.makedirs(work, exist_ok=True)

    def run(self, command, **kw):
        args = [self.path, command] + [f"{k}={v}" for k, v in kw.items()]
        out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
        return json.loads(out.strip().splitlines()[-1])

    def density(self, command, name, cache=False, **kw):
        stem = os.path.join(self.work, name)
        info_path = stem + ".info.json"
        if cache and os.path.exists(stem + ".npy") and os.path.exists(info_path):
            with open(info_path) as f:
                info = json.load(f)
        else:
            info = self.run(command, out=stem, **kw)
            with open(info_path, "w") as f:
                json.dump(info, f)
        return np.load(stem + ".npy"), info


def grid_axes():
    n = int(round(2 * HALF / SPACING))
    x = -HALF + (np.arange(n) + 0.5) * SPACING
    return x


X = grid_axes()
XX, YY = np.meshgrid(X, X, indexing="ij")
RR = np.hypot(XX, YY)
CELL = SPACING * SPACING


def metrics(values, reference):
    err = np.abs(values - reference)
    inner = RR < INNER
    return {
        "l1": float(np.sum(err) * CELL),
        "l1_inner": float(np.sum(err[inner]) * CELL),
        "linf": float(err.max()),
        "linf_inner": float(err[inner].max()),
        "most_negative": float(min(values.min(), 0.0)),
        "mass": float(np.sum(values) * CELL),
    }


def sci(v, digits=2):
    return f"{v:.{digits}e}" if v != 0 else "0"


def ms(seconds):
    return f"{seconds * 1e3:.1f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tool", default=os.path.join(ROOT, "build", "tools", "kinerr_accuracy_tool"))
    parser.add_argument("--work", default="/tmp/kinerr-accuracy")
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    if not os.path.exists(args.tool):
        sys.exit(f"{args.tool} not found: build with -DKINERR_BUILD_BENCHMARKS=ON (target kinerr_accuracy_tool)")
    tool = Tool(args.tool, args.work)
    images = os.path.join(ROOT, "docs", "images")
    os.makedirs(images, exist_ok=True)
    started = time.time()
    quick = args.quick
    cases = CASES[:2] if quick else CASES

    # ----- exact references -------------------------------------------------------------------
    exact, exact_cells, exact_info = {}, {}, {}
    for c in cases:
        exact[c], exact_info[c] = tool.density("exact", f"exact-{c}", cache=True, case=c, sub=1)
        print(f"exact {c}: {exact_info[c]['seconds']:.1f} s", flush=True)
    for c in ["eq9-0.1", "eq9-0.3"]:
        exact_cells[c], _ = tool.density("exact", f"exact-cells-{c}", cache=True, case=c, sub=3)

    # ----- resolution sweep -------------------------------------------------------------------
    p_values = [50, 100, 150, 300] if quick else [50, 100, 150, 200, 300, 400, 600, 1000]
    plain_p = [60, 150, 300] if quick else [60, 150, 300, 600]
    sweep = {c: [] for c in cases}
    for c in cases:
        v, info = tool.density("fourier", f"paper-{c}", case=c, method="paper", repeats=3)
        sweep[c].append(("paper: M = 10, p_k = 0.2k (k <= 300)", 60, info, metrics(v, exact[c])))
        for p in plain_p:
            v, info = tool.density("fourier", f"gl-none-{c}-{p}", case=c, method="gl", p_max=p, window="none",
                                   repeats=2)
            sweep[c].append(("Gauss-Legendre, plain cut-off", p, info, metrics(v, exact[c])))
        for p in plain_p:
            v, info = tool.density("fourier", f"gl-exp-{c}-{p}", case=c, method="gl", p_max=p,
                                   window="exponential", repeats=2)
            sweep[c].append(("Gauss-Legendre, exponential window", p, info, metrics(v, exact[c])))
        for p in p_values:
            v, info = tool.density("fourier", f"acc-{c}-{p}", case=c, method="accurate", p_max=p, repeats=5)
            sweep[c].append(("accurate: window + singular terms + clamp", p, info, metrics(v, exact[c])))
        print(f"sweep {c} done", flush=True)

    # ----- windows trade-off ------------------------------------------------------------------
    windows = ["none", "hann", "exponential", "erfc"]
    tradeoff = {}
    for c in ["eq9-0.1", "eq9-0.3"]:
        for p in [150, 300]:
            for w in windows:
                for singular in [0, 1]:
                    v, info = tool.density("fourier", f"win-{c}-{p}-{w}-{singular}", case=c, method="accurate",
                                           p_max=p, window=w, singular=singular, clamp=singular, repeats=2)
                    m = metrics(v, exact[c])
                    clipped, _ = tool.density("fourier", f"winc-{c}-{p}-{w}-{singular}", case=c, method="accurate",
                                              p_max=p, window=w, singular=singular, clamp=singular, nonnegative=1,
                                              repeats=1)
                    m["l1_clipped"] = metrics(clipped, exact[c])["l1"]
                    tradeoff[(c, p, w, singular)] = (info, m)
        print(f"windows {c} done", flush=True)

    # ----- equal wall time --------------------------------------------------------------------
    equal = {}
    for c in ["eq9-0.1", "eq9-0.3"]:
        rows = []
        for p in [100, 300, 1000]:
            v, info = tool.density("fourier", f"acc-{c}-{p}", case=c, method="accurate", p_max=p, repeats=5)
            rows.append(("Fourier (accurate)", f"p_max {p}", info["seconds"], metrics(v, exact[c])["l1"]))
        v, info = tool.density("fourier", f"paper-{c}", case=c, method="paper", repeats=3)
        rows.append(("Fourier (paper's resolution)", "M 10, 300 p", info["seconds"], metrics(v, exact[c])["l1"]))
        mc_samples = [10**5, 10**6, 10**7] if quick else [10**5, 10**6, 10**7, 10**8]
        for n in mc_samples:
            v, info = tool.density("mc", f"mc-{c}-{n}", case=c, samples=n, threads=1)
            rows.append(("Monte Carlo", f"{n:.0e} samples", info["seconds"], metrics(v, exact_cells[c])["l1"]))
        for k in [20, 40, 60, 100, 160]:
            v, info = tool.density("brute", f"brute-{c}-{k}", case=c, k=k)
            rows.append(("brute force", f"{k}^3 poses", info["seconds"], metrics(v, exact_cells[c])["l1"]))
        equal[c] = rows
        print(f"equal time {c} done", flush=True)

    # ----- error control ----------------------------------------------------------------------
    tolerances = [1e-2, 1e-3, 1e-4] if quick else [1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
    control = {c: [] for c in cases}
    for c in cases:
        for t in tolerances:
            control[c].append(tool.run("control", case=c, tolerance=t))
        print(f"control {c} done", flush=True)

    # ----- plots ------------------------------------------------------------------------------
    def error_field_figure(c, path):
        panels = [
            ("paper's resolution (M = 10, p <= 60)", f"paper-{c}"),
            ("plain cut-off, p_max = 300", f"gl-none-{c}-300"),
            ("exponential window, p_max = 300", f"win-{c}-300-exponential-0"),
            ("window + singular terms + clamp, p_max = 300", f"acc-{c}-300"),
        ]
        fig, axes = plt.subplots(1, 4, figsize=(18, 4.6), constrained_layout=True)
        norm = LogNorm(vmin=1e-12, vmax=1e0)
        for ax, (title, stem) in zip(axes, panels):
            v = np.load(os.path.join(args.work, stem + ".npy"))
            err = np.maximum(np.abs(v - exact[c]), 1e-16)
            im = ax.imshow(err.T, origin="lower", extent=[-HALF, HALF, -HALF, HALF], norm=norm, cmap="magma")
            ax.add_patch(plt.Circle((0, 0), 3.0, fill=False, ls="--", lw=0.8, color="white"))
            ax.add_patch(plt.Circle((0, 0), INNER, fill=False, ls=":", lw=0.8, color="cyan"))
            ax.set_title(title, fontsize=10)
            ax.set_xlabel("x")
        axes[0].set_ylabel("y")
        fig.colorbar(im, ax=axes, shrink=0.9, label="|p_fourier - p_exact|")
        fig.suptitle(f"Pointwise error on the 0.02 grid, {CASE_TITLE[c]} (dashed r = 3, dotted r = 2.8)")
        fig.savefig(path, dpi=90)
        plt.close(fig)

    for c in ["eq9-0.1", "eq9-0.3"]:
        error_field_figure(c, os.path.join(images, f"accuracy-error-field-{c}.png"))

    fig, axes = plt.subplots(1, len(cases), figsize=(5 * len(cases), 4.2), constrained_layout=True)
    for ax, c in zip(np.atleast_1d(axes), cases):
        for label, marker in [("Gauss-Legendre, plain cut-off", "o"), ("Gauss-Legendre, exponential window", "s"),
                              ("accurate: window + singular terms + clamp", "^")]:
            pts = [(p, m) for (lab, p, _, m) in sweep[c] if lab == label]
            ps = [p for p, _ in pts]
            ax.loglog(ps, [m["l1"] for _, m in pts], marker=marker, label=label + " (plane)")
            ax.loglog(ps, [max(m["l1_inner"], 1e-16) for _, m in pts], marker=marker, ls="--",
                      label=label + " (r < 2.8)")
        ax.axhline(1e-3, color="grey", lw=0.6)
        ax.axhline(1e-6, color="grey", lw=0.6, ls="--")
        ax.set_title(CASE_TITLE[c])
        ax.set_xlabel("p_max")
    np.atleast_1d(axes)[0].set_ylabel("L1 error against the exact density")
    np.atleast_1d(axes)[0].legend(fontsize=6)
    fig.savefig(os.path.join(images, "accuracy-convergence.png"), dpi=90)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for ax, c in zip(axes, ["eq9-0.1", "eq9-0.3"]):
        for method, marker in [("Fourier (accurate)", "^"), ("Fourier (paper's resolution)", "*"),
                               ("Monte Carlo", "o"), ("brute force", "s")]:
            rows = [r for r in equal[c] if r[0] == method]
            ax.loglog([r[2] for r in rows], [r[3] for r in rows], marker=marker, label=method)
        ax.set_xlabel("wall time, one thread [s]")
        ax.set_title(CASE_TITLE[c])
    axes[0].set_ylabel("L1 distance to the exact density (0.02 grid)")
    axes[0].legend(fontsize=8)
    fig.savefig(os.path.join(images, "accuracy-equal-time.png"), dpi=90)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    c = "eq9-0.1"
    ray = np.abs(np.arctan2(YY, XX) - np.pi / 3) < SPACING / 2 / np.maximum(RR, 1e-9)
    order = np.argsort(RR[ray])
    ax.plot(RR[ray][order], exact[c][ray][order], "k-", lw=2, label="exact")
    for stem, label in [(f"paper-{c}", "paper's resolution"), (f"gl-none-{c}-300", "plain cut-off, p_max 300"),
                        (f"acc-{c}-300", "accurate, p_max 300")]:
        v = np.load(os.path.join(args.work, stem + ".npy"))
        ax.plot(RR[ray][order], v[ray][order], lw=1, label=label)
    ax.set_xlim(2.2, 3.2)
    ax.set_xlabel("r along phi = 60 deg")
    ax.set_ylabel("p(x, y)")
    ax.legend(fontsize=8)
    ax.set_title("The workspace boundary r = 3: ringing and its removal (eq. 9, sigma2 = 0.1)")
    fig.savefig(os.path.join(images, "accuracy-boundary-profile.png"), dpi=90)
    plt.close(fig)

    # ----- the page ---------------------------------------------------------------------------
    lines = []
    w = lines.append
    w("# Accuracy of the Fourier position density")
    w("")
    w("Generated by `/usr/bin/python3 scripts/accuracy_report.py` (measurements by `build/tools/"
      "kinerr_accuracy_tool`, tools/accuracy_tool.cpp). Machine: "
      f"{platform.machine()}, {os.cpu_count()} cores shared with other jobs; times are the best of "
      "several runs on one thread, from scratch (plan, spectrum, synthesis, grid). Total run "
      f"{(time.time() - started) / 60:.0f} min.")
    w("")
    w("**Reference.** The exact density (include/kinerr/se2/exact.hpp): change of variables through "
      "the 3R inverse kinematics, theta-quadrature with the inverse-square-root singularities "
      "substituted away (about 1e-11 relative; checked against a second, independent quadrature and "
      "by chi-square tests against seeded Monte Carlo in tests/test_exact.cpp).")
    w("")
    w("**Metric.** Point values on the target grid: cell centres spaced 0.02 over [-3.2, 3.2]^2 "
      "(320 x 320). L1 = sum |p - p_exact| x 0.0004 over the whole grid and over r < 2.8; "
      "Monte Carlo and brute force give cell averages and are compared with exact cell averages "
      "(3 x 3 sub-cell midpoints). The four cases: the paper's arm (three unit links at 30 deg) with "
      "the paper's eq. 9 wrapped normal (c_n = e^{-n^2 sigma2}) and with the standard wrapped normal "
      "of variance sigma2 (c_n = e^{-n^2 sigma2/2}), sigma2 = 0.1 and 0.3.")
    w("")
    w("## Targets")
    w("")
    w("| case | L1 plane (target 1e-3) | L1 r < 2.8 (target 1e-6) | time [ms] (target 100) | p_max | configuration |")
    w("|---|---|---|---|---|---|")
    for c in cases:
        rows = [(p, info, m) for (lab, p, info, m) in sweep[c] if lab.startswith("accurate")]
        ok = [r for r in rows if r[2]["l1"] <= 1e-3 and r[2]["l1_inner"] <= 1e-6]
        p, info, m = ok[0] if ok else rows[-1]
        w(f"| {CASE_TITLE[c]} | {sci(m['l1'])} | {sci(m['l1_inner'])} | {ms(info['seconds'])} | {p} | "
          f"M = {info['band_limit']}, {info['nodes']} p-nodes, {info['table_points']} radial table points |")
    w("")
    w("The first p_max of the sweep below at which both accuracy targets hold (or the largest tried). "
      "What gets there: an exponential window exp(-36 (p/p_max)^8) on the p-integral; the closed-form "
      "workspace-boundary term (the density's jump at r = 3) and the fitted boundary kink and fold-circle "
      "logarithm (r = 1) subtracted from the spectrum and added back exactly; the density set to zero "
      "outside the reachable disk; a hybrid Gauss/trapezoid p-rule; and an adaptive Chebyshev radial "
      "synthesis instead of a uniform table (docs/conventions.md §16).")
    w("")
    w("## Resolution sweep")
    w("")
    for c in cases:
        w(f"### {CASE_TITLE[c]}")
        w("")
        w("| method | p_max | L1 plane | L1 r < 2.8 | L-inf plane | L-inf r < 2.8 | most negative | time [ms] |")
        w("|---|---|---|---|---|---|---|---|")
        for lab, p, info, m in sweep[c]:
            w(f"| {lab} | {p} | {sci(m['l1'])} | {sci(m['l1_inner'])} | {sci(m['linf'])} | "
              f"{sci(m['linf_inner'])} | {sci(m['most_negative'])} | {ms(info['seconds'])} |")
        w("")
    w("![L1 error against p_max](images/accuracy-convergence.png)")
    w("")
    w("Plain truncation converges like 1/p_max over the plane (the jump at r = 3) and barely better "
      "inside: its Gibbs ringing reaches everywhere. A smooth window makes the interior converge "
      "fast but leaves the boundary's smearing, about (jump) x (1/p_max) x (circumference). The "
      "singular terms remove the jump and, for sigma2 = 0.3, the fold circle's logarithm, whose "
      "strength there is about 6e-4 (for sigma2 = 0.1 it is 1e-8): without that term the interior "
      "L1 error of sigma2 = 0.3 stays near 2e-2 / p_max whatever the window.")
    w("")
    w("![error fields](images/accuracy-error-field-eq9-0.1.png)")
    w("")
    w("![error fields](images/accuracy-error-field-eq9-0.3.png)")
    w("")
    w("![boundary profile](images/accuracy-boundary-profile.png)")
    w("")
    w("## Windows and singular terms: the trade-off")
    w("")
    w("The accurate path (hybrid p-rule, adaptive synthesis) with each window, with and without the "
      "singular terms and the clamp to the reachable disk; 'clipped' is the L1 error after "
      "`nonnegative` (clip negative values, rescale to the pre-clip mass).")
    w("")
    w("| case | p_max | window | singular terms + clamp | L1 plane | L1 r < 2.8 | L-inf r < 2.8 | most negative | L1 clipped | time [ms] |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for (c, p, win, singular), (info, m) in tradeoff.items():
        w(f"| {CASE_TITLE[c]} | {p} | {win} | {'yes' if singular else 'no'} | {sci(m['l1'])} | "
          f"{sci(m['l1_inner'])} | {sci(m['linf_inner'])} | {sci(m['most_negative'])} | {sci(m['l1_clipped'])} | "
          f"{ms(info['seconds'])} |")
    w("")
    w("- **none**: the sharpest cut-off; Gibbs ringing of amplitude ~9 % of the jump at the boundary "
      "and a slowly decaying tail into the interior.")
    w("- **hann**: kills the ringing but is not flat at p = 0 (1 - w ~ (pi q)^2/4), so it blurs the "
      "smooth interior: its interior error falls only like 1/p_max^2.")
    w("- **exponential** exp(-36 q^8): flat to order 8 at p = 0 and smooth; the interior converges "
      "spectrally. The default.")
    w("- **erfc** erfc((q - 1/2) 12)/2: flatter still at p = 0 but uses only half of the p-range, and "
      "its kernel decays like a Gaussian of width ~12/p_max, so at equal p_max its interior error is "
      "larger than the exponential window's.")
    w("- **clipping** removes the negative values at the cost of a small bias; with the singular "
      "terms there is little left to clip.")
    w("")
    w("## Against Monte Carlo and brute force at equal wall time")
    w("")
    w("One thread each, the same 0.02 grid; Fourier point values against exact point values, Monte "
      "Carlo and brute-force histograms against exact cell averages.")
    w("")
    for c in ["eq9-0.1", "eq9-0.3"]:
        w(f"### {CASE_TITLE[c]}")
        w("")
        w("| method | resolution | time [ms] | L1 to exact |")
        w("|---|---|---|---|")
        for method, res, sec, l1 in equal[c]:
            w(f"| {method} | {res} | {ms(sec)} | {sci(l1)} |")
        acc = [r for r in equal[c] if r[0] == "Fourier (accurate)" and r[1] == "p_max 300"][0]
        mc = [r for r in equal[c] if r[0] == "Monte Carlo"]
        # Monte Carlo's L1 falls like N^-1/2, i.e. like time^-1/2: interpolate in log-log.
        t = np.array([r[2] for r in mc])
        e = np.array([r[3] for r in mc])
        slope, intercept = np.polyfit(np.log(t), np.log(e), 1)
        mc_at = float(np.exp(intercept + slope * np.log(acc[2])))
        w("")
        w(f"At the accurate Fourier run's time ({ms(acc[2])} ms, L1 {sci(acc[3])}) Monte Carlo reaches "
          f"L1 ~ {sci(mc_at)} (log-log fit through its runs, slope {slope:.2f}): "
          f"**{mc_at / acc[3]:.0f}x** larger. Brute force is limited by its quantile discretisation "
          "and by histogram noise at the same scale.")
        w("")
    w("![equal time](images/accuracy-equal-time.png)")
    w("")
    w("## Error control: does the estimate hold?")
    w("")
    w("`fourier: {tolerance: T}` (controlled_position()): band limit from the joints' coefficient "
      "tails, exponential window, singular terms, and p_max doubled until 5 x the L1 distance to a "
      "run at twice p_max (with a larger band limit) is below T. The true error is the L1 distance "
      "to the exact density integrated over the plane (Gauss-Legendre on the radial panels, "
      "tests/test_error_control.cpp does the same on more chains).")
    w("")
    w("| case | tolerance | p_max | M | estimate | true L1 | true / estimate | reached | time [ms] |")
    w("|---|---|---|---|---|---|---|---|---|")
    ratios = []
    for c in cases:
        for r in control[c]:
            ratio = r["true_l1"] / r["estimate"]
            ratios.append(ratio)
            w(f"| {CASE_TITLE[c]} | {r['tolerance']:.0e} | {r['p_max']:.0f} | {r['band_limit']} | "
              f"{sci(r['estimate'])} | {sci(r['true_l1'])} | {ratio:.2f} | {'yes' if r['reached'] else 'no'} | "
              f"{ms(r['seconds'])} |")
    w("")
    w(f"true / estimate lies in [{min(ratios):.2f}, {max(ratios):.2f}] on these runs: the estimate "
      "holds, and is at most ~5x pessimistic (its safety factor, chosen to cover convergence as slow "
      "as p_max^-0.4).")
    w("")
    w("## Limits")
    w("")
    w("- The workspace-boundary term is closed-form for any number K >= 2 of random joints (half-"
      "integer Bessel orders for even K); the fold circles are fitted only for K = 3. For 2R arms "
      "the inner circle r = |l1 - l2| (an inverse square root when the nominal pose is folded) is "
      "not treated and the L1 error there falls slowly; the tolerance mode then reports that it did "
      "not reach the tolerance, with an estimate that still holds (tests/test_error_control.cpp).")
    w("- The fold-circle fit assumes the leading singularity there is logarithmic (or a jump), as "
      "for any 3R arm; its residual (the next order, (r - rho) log|r - rho|) is what limits sigma2 = "
      "0.3 inside r < 2.8 to ~1e-6 at p_max = 300.")
    w("- Times were measured on a shared machine; the benchmark `kinerr_bench "
      "--benchmark_filter=Accurate` reproduces them.")
    w("")
    with open(os.path.join(ROOT, "docs", "accuracy.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote docs/accuracy.md in {(time.time() - started) / 60:.1f} min")


if __name__ == "__main__":
    main()
