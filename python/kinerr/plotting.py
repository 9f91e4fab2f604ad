"""Pictures of kinerr results on matplotlib. Every helper takes an `ax` (a new figure's axes when
None) and returns what it drew on, so that pictures compose with the user's own figures.

    import kinerr, kinerr.plotting as kp
    ax = kp.position_density(result.density("fourier", "cartesian"), chain=result.config.chain,
                             hdr=result.queries.hdr)
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from . import _core

__all__ = ["position_density", "orientation_marginal", "monte_carlo_vs_fourier", "density_xy",
           "plot_workspace"]


def _axes(ax: Any, count: int = 1) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, axes = plt.subplots(1, count, figsize=(4.2 * count, 3.6), squeeze=False)
    return axes[0][0] if count == 1 else list(axes[0])


def density_xy(density: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(X, Y, P) arrays of a position density for pcolormesh/contour: cell centres of a
    cartesian_xy grid (P[i, j] at x_i, y_j), or the polar points r_j (cos, sin) phi_l (closed
    over phi). A cartesian_xytheta density is integrated over theta."""
    kind = density.kind
    values = np.asarray(density.values)
    if kind == _core.GridKind.cartesian_xytheta:
        values = values.sum(axis=2) * density.axes[2].step
        kind = _core.GridKind.cartesian_xy
    if kind == _core.GridKind.cartesian_xy:
        x, y = density.axis_values[0], density.axis_values[1]
        X, Y = np.meshgrid(x, y, indexing="ij")
        return X, Y, values
    if kind == _core.GridKind.polar_rphi:
        r, phi = density.axis_values
        phi = np.append(phi, phi[0] + 2 * np.pi)
        values = np.concatenate([values, values[:, :1]], axis=1)
        R, PHI = np.meshgrid(r, phi, indexing="ij")
        return R * np.cos(PHI), R * np.sin(PHI), values
    raise ValueError(f"position_density: a position density is needed, got a {kind} grid")


def position_density(density: Any, ax: Any = None, chain: Any = None,
                     hdr: Optional[Sequence[Any]] = None, colorbar: bool = True,
                     cmap: str = "viridis", title: Optional[str] = None) -> Any:
    """The position density p(x, y) (cartesian, polar or full grid) as a colour map; with `chain`
    the nominal arm (base, joints, tool point) over it; with `hdr` (HdrAnswer list, e.g.
    result.queries.hdr) the highest-density regions as contours p = level, labelled with their
    probabilities. Returns `ax`."""
    ax = _axes(ax)
    X, Y, P = density_xy(density)
    mesh = ax.pcolormesh(X, Y, P, shading="gouraud" if density.kind == _core.GridKind.polar_rphi
                         else "auto", cmap=cmap)
    if colorbar and ax.figure is not None:
        unit = density.axes[0].unit
        ax.figure.colorbar(mesh, ax=ax, label=f"p(x, y) [1/{unit}^2]")
    if hdr:
        levels = sorted({float(h.level) for h in hdr})
        labels = {float(h.level): f"{100 * h.probability:g} %" for h in hdr}
        if len(levels) and P.max() > min(levels):
            contours = ax.contour(X, Y, P, levels=levels, colors="white", linewidths=0.9)
            ax.clabel(contours, fmt=lambda level: labels.get(float(level), ""), fontsize=7)
    if chain is not None:
        arm = np.asarray(_core.nominal_arm(chain))
        ax.plot(arm[:, 0], arm[:, 1], "-o", color="orange", markersize=3, linewidth=1.2,
                label="nominal arm")
    unit = density.axes[0].unit
    ax.set_xlabel(f"x [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    ax.set_aspect("equal")
    if title is not None:
        ax.set_title(title)
    elif density.method:
        ax.set_title(density.method)
    return ax


def orientation_marginal(density: Any, ax: Any = None, label: Optional[str] = None,
                         degrees: bool = True, **line: Any) -> Any:
    """The orientation density p(theta) (an orientation grid, or a full grid integrated over
    x, y) as a curve, per degree or per radian. Returns `ax`."""
    ax = _axes(ax)
    values = np.asarray(density.values)
    if density.kind == _core.GridKind.cartesian_xytheta:
        theta = density.axis_values[2]
        values = values.sum(axis=(0, 1)) * density.axes[0].step * density.axes[1].step
    elif density.kind == _core.GridKind.orientation:
        theta = density.axis_values[0]
    else:
        raise ValueError(f"orientation_marginal: an orientation density is needed, got a "
                         f"{density.kind} grid")
    scale = np.pi / 180 if degrees else 1.0
    ax.plot(theta / scale, values * scale, label=label or density.method or None, **line)
    ax.set_xlabel("theta [deg]" if degrees else "theta [rad]")
    ax.set_ylabel("p(theta) [1/deg]" if degrees else "p(theta) [1/rad]")
    if label or density.method:
        ax.legend(fontsize=8)
    return ax


def monte_carlo_vs_fourier(result: Any, grid: str = "cartesian", ax: Any = None,
                           hdr: bool = True) -> Any:
    """Fourier and Monte Carlo densities of one grid of a RunResult side by side on one colour
    scale (position grids), or as two curves on one axes (orientation). `ax`: two axes for a
    position grid, one for orientation. Returns what it drew on."""
    fourier = result.density("fourier", grid)
    monte_carlo = result.density("monte_carlo", grid)
    if grid == "orientation":
        ax = _axes(ax)
        orientation_marginal(fourier, ax=ax, label="Fourier")
        orientation_marginal(monte_carlo, ax=ax, label="Monte Carlo", linestyle="--")
        return ax
    axes = _axes(ax, 2)
    queries = result.queries if hdr else None
    regions = queries.hdr if queries is not None else None
    for a, d, title in ((axes[0], fourier, "Fourier"), (axes[1], monte_carlo, "Monte Carlo")):
        position_density(d, ax=a, chain=result.config.chain, hdr=regions, colorbar=False,
                         title=title)
    top = max(np.asarray(fourier.values).max(), np.asarray(monte_carlo.values).max())
    for a in axes:
        for mesh in a.collections[:1]:
            mesh.set_clim(0.0, top)
    return axes


def plot_workspace(result: Any, ax: Any = None, cmap: Optional[str] = None,
                   colorbar: bool = True, title: Optional[str] = None) -> Any:
    """The workspace picture of a sweep (kinerr.sweep's SweepResult), as `kinerr sweep` draws
    NAME-sweep.png: every pose's target point (x0, y0) coloured by the picture's column
    (sweep.picture: P(|x - x0| < E) or the radius holding P; the default colour map, viridis for
    a probability and viridis_r for a radius, makes worse darker), the worst pose's nominal arm
    drawn and its point ringed. Artists, in order:
    ax.collections[0] the points (array: the column), ax.collections[1] the ring; ax.lines[0]
    the worst pose's arm. Returns `ax`."""
    ax = _axes(ax)
    column = result.picture_column
    x, y, c = result.column("x0"), result.column("y0"), result.column(column)
    if cmap is None:  # dark = worse: a low probability, a large radius
        cmap = "viridis_r" if result.worse_is_larger else "viridis"
    points = ax.scatter(x, y, c=c, cmap=cmap, s=18, zorder=2)
    w = result.worst_pose
    arm = np.asarray(result.nominal_arm(w))
    ax.plot(arm[:, 0], arm[:, 1], "-o", color="tab:red", markersize=3, linewidth=1.5,
            label=f"worst pose {int(result.column('pose')[w])}", zorder=3)
    ax.scatter([x[w]], [y[w]], s=160, facecolors="none", edgecolors="tab:red", linewidths=1.5,
               zorder=4)
    unit = result.config.run.chain.length_unit
    ax.set_xlabel(f"x [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    ax.set_aspect("equal")
    ax.legend(fontsize=8, loc="best")
    if colorbar:
        ax.figure.colorbar(points, ax=ax, label=column)
    ax.set_title(title if title is not None else f"{result.config.run.name}: {column}")
    return ax
