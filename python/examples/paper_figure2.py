"""The paper's Figure 2 through the Python module, drawn with matplotlib.

Wang & Chirikjian, section 4: three unit links, every joint at theta0 = 30 deg with a wrapped
normal error in the paper's eq. 9 convention, sigma^2 = 0.1. Left: the SE(2) Fourier method at the
paper's resolution (|m|, |n| <= 10, p_k = 0.2 k for k = 1..300); right: the paper's brute force
(60 quantile samples per joint, 60^3 poses). Both on 160 x 160 cells over [-3.2, 3.2]^2.

    python3 python/examples/paper_figure2.py --out figure2.png

The script checks its own numbers and exits with status 1 if they are off (see check()).
"""

import argparse
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

import kinerr  # noqa: E402

SIGMA2 = 0.1
BAND_LIMIT = 10
DP, P_COUNT = 0.2, 300
EXTENT, CELLS = 3.2, 160
SAMPLES_PER_JOINT = 60

# The paper's p-grid omits the p = 0 end correction, which shifts the whole position density by
# -dp^2 / (24 pi) (docs/conventions.md, section 6). All of the arm's mass lies inside the plot
# (reach 3 < 3.2), so the mass over the plot is 1 - area dp^2 / (24 pi) = 0.97827. The remaining
# deviation (O(dp^4) terms, ringing of the p cut-off across the square's edge) is below 1e-3.
EXPECTED_MASS = 1.0 - (2 * EXTENT) ** 2 * DP**2 / (24 * math.pi)
MASS_TOLERANCE = 1e-3
# L1 between the two panels: by the triangle inequality at most L1(Fourier, truth) +
# L1(truth, brute force). With 1e7 Monte Carlo samples standing in for the truth, `kinerr paper`
# measures 0.081 (the -0.022 shift above, ringing at the workspace boundary r = 3 and point values
# against cell averages) + 0.074 (60 quantiles per joint) = 0.155. A wrong sign, index or
# normalisation anywhere gives L1 of order 1.
L1_BOUND = 0.16


def compute():
    """Fourier and brute-force position densities of the paper's arm on the same cells."""
    link = kinerr.SE2Link(1.0, math.radians(30), kinerr.WrappedNormal.paper_eq9(SIGMA2))
    arm = kinerr.SE2Chain([link, link, link])
    plan = kinerr.SE2SpectrumPlan(BAND_LIMIT, kinerr.RadialQuadrature.paper_uniform(DP, P_COUNT))
    grid = kinerr.make_cartesian_grid(-EXTENT, EXTENT, CELLS)
    x, y = grid.axis_values
    r_max = math.hypot(abs(x).max(), abs(y).max())
    fourier = kinerr.SE2PositionDensity(plan, plan.position_row(arm), r_max).on_grid(grid)
    brute = kinerr.brute_force(arm, grid, samples_per_factor=SAMPLES_PER_JOINT)
    return fourier, brute


def draw(fourier, brute, path):
    """Two panels with a shared colour scale (negative ringing shows below zero)."""
    low = min(0.0, fourier.values.min(), brute.values.min())
    high = max(fourier.values.max(), brute.values.max())
    # One linear scale from `low` to `high`: zero is white, positive values run through yellow,
    # orange and red to indigo, negative values (the Fourier sum's ringing) are blue.
    levels = 512
    below = round(levels * -low / (high - low))
    positive = matplotlib.colors.LinearSegmentedColormap.from_list(
        "positive", ["white", "gold", "darkorange", "red", "indigo"])
    negative = matplotlib.colors.LinearSegmentedColormap.from_list("negative", ["navy", "lightblue"])
    below_colours = negative(np.linspace(0.0, 1.0, below))
    # Values within one level (range / 512) below zero are drawn white, as kinerr's own figures
    # do, so that the paper p-grid's uniform -dp^2/(24 pi) = -5e-4 shift does not tint the plane.
    below_colours[-1:] = (1.0, 1.0, 1.0, 1.0)
    cmap = matplotlib.colors.ListedColormap(
        np.vstack([below_colours, positive(np.linspace(0.0, 1.0, levels - below))]))
    norm = matplotlib.colors.Normalize(vmin=low, vmax=high)
    figure, axes = plt.subplots(1, 2, figsize=(11, 5), constrained_layout=True)
    panels = [(fourier, f"Fourier propagation (M = {BAND_LIMIT})"),
              (brute, f"Brute force ({SAMPLES_PER_JOINT}^3)")]
    for ax, (density, title) in zip(axes, panels):
        # values[i_x, i_y]: transpose so that x runs to the right and y up.
        image = ax.imshow(density.values.T, origin="lower", cmap=cmap, norm=norm,
                          extent=(-EXTENT, EXTENT, -EXTENT, EXTENT))
        ax.add_patch(plt.Circle((0, 0), 3.0, fill=False, linestyle="--", color="0.4"))
        ax.set_title(title)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    figure.colorbar(image, ax=axes, label="p(x, y) [1/m^2]")
    figure.suptitle(f"Marginal error density p(x, y), sigma^2 = {SIGMA2} (paper Fig. 2)")
    figure.savefig(path, dpi=100)
    plt.close(figure)


def check(fourier, brute, path):
    """The figure's numbers against what they must be; returns the failures."""
    mass = kinerr.total_mass(fourier)
    l1 = kinerr.l1_distance(fourier, brute)
    print(f"Fourier mass {mass:.5f} (expected {EXPECTED_MASS:.5f} +- {MASS_TOLERANCE}), "
          f"brute-force mass {kinerr.total_mass(brute):.5f}, L1(Fourier, brute force) {l1:.4f} "
          f"(bound {L1_BOUND})")
    failures = []
    if abs(mass - EXPECTED_MASS) > MASS_TOLERANCE:
        failures.append(f"Fourier mass {mass} is not {EXPECTED_MASS} +- {MASS_TOLERANCE}")
    if abs(kinerr.total_mass(brute) - 1.0) > 1e-12:  # every pose lies inside the plot
        failures.append("brute-force mass is not 1")
    if not l1 < L1_BOUND:
        failures.append(f"L1(Fourier, brute force) = {l1} is not below {L1_BOUND}")
    if not np.isfinite(fourier.values).all():
        failures.append("non-finite Fourier values")
    if not (path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"):
        failures.append(f"{path} is not a PNG file")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("paper-figure2.png"),
                        help="PNG file to write (default: paper-figure2.png)")
    args = parser.parse_args()
    fourier, brute = compute()
    draw(fourier, brute, args.out)
    print(f"wrote {args.out}")
    failures = check(fourier, brute, args.out)
    for failure in failures:
        print(f"FAIL: {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
