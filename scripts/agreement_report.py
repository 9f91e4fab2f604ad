#!/usr/bin/env python3
"""Issue 12's two arms in every Fourier mode against Monte Carlo (docs/accuracy.md, "Agreement").

Runs `kinerr run` on the general 3R arm with a base offset and the 4R arm (base and tool offsets,
four joint families) for each mode, with N Monte Carlo samples (default 1e7), and prints from each
NAME-report.json the cross-check: the largest query |z| with its family-wise limit, and the
cell-averaged cartesian density's L1 distance to the histogram over the noise floor.

    scripts/agreement_report.py [--kinerr build/cli/kinerr] [--samples 10000000] [--out DIR]
                                [--arms 3R,4R] [--modes explicit,resolution,...]
"""
import argparse
import json
import pathlib
import subprocess
import tempfile
import time

ARM3 = """
chain:
  base: {x: 0.1, y: -0.2, theta: 15}
  links:
    - {length: 0.5, nominal_angle: 40, joint_error: {family: von_mises, stddev: 6}}
    - {length: 0.4, nominal_angle: -60, joint_error: {family: wrapped_normal, stddev: 5}}
    - {length: 0.3, nominal_angle: 80, joint_error: {family: wrapped_normal, stddev: 4}}
grids:
  cartesian: {x: [0.5, 1.2], y: [0.1, 0.8], count: 70}
"""
ARM4 = """
chain:
  base: {x: 0.1, y: -0.2, theta: 15}
  tool: {x: 0.05, y: 0.02, theta: 0}
  links:
    - {length: 0.5, nominal_angle: 40, joint_error: {family: von_mises, stddev: 6}}
    - {length: 0.4, nominal_angle: -60, joint_error: {family: uniform, width: 10}}
    - {length: 0.3, nominal_angle: 80, joint_error: {family: wrapped_cauchy, scale: 2}}
    - length: 0.2
      nominal_angle: 25
      joint_error:
        family: mixture
        components:
          - {weight: 0.7, family: wrapped_normal, stddev: 3}
          - {weight: 0.3, family: wrapped_normal, stddev: 9, offset: 5}
grids:
  cartesian: {x: [0.2, 1.4], y: [-0.2, 1.0], count: 120}
"""
MODES = {
    "explicit": "{band_limit: 80, p_grid: {rule: gauss_legendre, p_max: 400, panels: 80, order: 10}}",
    "resolution": "{resolution: {tolerance: 1.0e-5}}",
    "tool_frame": "{frame: tool, band_limit: 80, p_grid: {rule: gauss_legendre, p_max: 400, panels: 80, order: 10}}",
    "tolerance": "{tolerance: 1.0e-3}",
    "p_max": "{p_max: 400, band_limit: 60}",
    "nonnegative": "{tolerance: 1.0e-3, nonnegative: true}",
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kinerr", default="build/cli/kinerr")
    ap.add_argument("--samples", type=int, default=10_000_000)
    ap.add_argument("--out", default=None)
    ap.add_argument("--arms", default="3R,4R")
    ap.add_argument("--modes", default=",".join(MODES))
    ap.add_argument("--no-queries", action="store_true", help="densities only")
    args = ap.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="agreement-"))
    out.mkdir(parents=True, exist_ok=True)
    print(f"| arm | mode | largest query abs(z) | limit | L1 / noise floor | L1 | floor | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for arm, body in (("3R", ARM3), ("4R", ARM4)):
        if arm not in args.arms.split(","):
            continue
        for mode, fourier in MODES.items():
            if mode not in args.modes.split(","):
                continue
            name = f"arm{arm}-{mode}"
            text = (f"name: {name}\nunits: {{length: m, angle: deg}}\n{body}fourier: {fourier}\n"
                    f"methods: {{fourier: true, monte_carlo: {{samples: {args.samples}, seed: 12}}}}\n"
                    + ("" if args.no_queries else
                       "queries: {eps: [0.05, 0.1], delta: [5], radii: [0.5, 0.9], hdr: [0.5, 0.9]}\n")
                    +
                    "outputs: {npy: false, png: false, report: true}\n")
            cfg = out / f"{name}.yaml"
            cfg.write_text(text)
            start = time.time()
            proc = subprocess.run([args.kinerr, "run", str(cfg), "--out", str(out), "--progress",
                                   "never"], capture_output=True, text=True)
            rc = proc.returncode
            wall = time.time() - start
            report = out / f"{name}-report.json"
            if rc != 0 or not report.exists():
                why = proc.stderr.strip().splitlines()[-1:] or [""]
                print(f"| {arm} | {mode} | exit {rc}: {why[0][:200]} | | | | | {wall:.0f} |")
                continue
            cc = json.loads(report.read_text())["cross_check"]
            zs = [c["statistic"] for c in cc["checks"] if c["quantity"].startswith("queries")]
            l1 = [c for c in cc["checks"] if ": L1" in c["quantity"]][0]
            zmax = f"{max(zs):.2f}" if zs else "(no queries)"
            print(f"| {arm} | {mode} | {zmax} | {cc['z_limit']:.2f} | {l1['statistic']:.3f} | "
                  f"{l1['fourier']:.4g} | {l1['reference_value']:.4g} | {wall:.0f} |", flush=True)


if __name__ == "__main__":
    main()
