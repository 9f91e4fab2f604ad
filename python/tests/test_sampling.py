"""Monte Carlo and brute force through the bindings."""

import math

import numpy as np
import pytest

import kinerr


@pytest.fixture(scope="module")
def arm():
    return kinerr.paper_chain(0.1)


def test_monte_carlo_is_seeded_and_thread_independent(arm):
    grid = kinerr.make_cartesian_grid(-3.2, 3.2, 40)
    one = kinerr.monte_carlo(arm, grid, samples=300_000, seed=3, threads=1)
    two = kinerr.monte_carlo(arm, grid, samples=300_000, seed=3, threads=2)
    np.testing.assert_array_equal(one.values, two.values)
    other = kinerr.monte_carlo(arm, grid, samples=300_000, seed=4)
    assert not np.array_equal(one.values, other.values)
    assert not grid.values.any()  # the template is left untouched
    assert one.method == "monte_carlo" and one.parameters["samples"] == 300_000
    assert kinerr.total_mass(one) == pytest.approx(1.0, abs=1e-12)  # reach 3 < 3.2: all inside


def test_chain_and_factor_paths_draw_the_same_numbers(arm):
    grids = [kinerr.make_orientation_grid(36), kinerr.make_cartesian_grid(-3.2, 3.2, 20)]
    by_chain = kinerr.monte_carlo(arm, grids, samples=100_000, seed=9)
    by_factors = kinerr.monte_carlo(kinerr.factorize(arm), grids, samples=100_000, seed=9)
    assert isinstance(by_chain, list) and len(by_chain) == 2
    for a, b in zip(by_chain, by_factors):
        # Identical draws; only poses within rounding of a cell edge may bin differently.
        moved = np.abs(a.values - b.values).sum() / np.abs(a.values).sum()
        assert moved < 1e-3


def test_orientation_histogram_against_the_closed_form(arm):
    # theta_ee is a wrapped normal of variance 6 sigma2 around 90 deg (three eq. 9 joints).
    grid = kinerr.make_orientation_grid(36)
    n = 1_000_000
    histogram = kinerr.monte_carlo(arm, grid, samples=n, seed=1)
    bf = kinerr.brute_force(arm, grid, samples_per_factor=40)
    (theta,) = grid.axis_values
    edges = np.append(theta - grid.axes[0].step / 2, theta[-1] + grid.axes[0].step / 2)
    s = math.sqrt(6 * 0.1)
    k = np.arange(-10, 11)[:, None]
    cdf = (0.5 * (1 + np.vectorize(math.erf)((edges - math.pi / 2 + 2 * math.pi * k) / (s * math.sqrt(2))))).sum(0)
    cell_probability = np.diff(cdf)
    expected = cell_probability / grid.axes[0].step
    # Sampling noise: per-cell standard error sqrt(q (1 - q) / n) / step; 6 of them allowed.
    noise = np.sqrt(cell_probability * (1 - cell_probability) / n) / grid.axes[0].step
    assert np.all(np.abs(histogram.values - expected) < 6 * noise + 1e-12)
    # Brute force's 40^3 quantile poses: its L1 error is a discretisation error, measured 0.011.
    assert kinerr.l1_distance(bf, kinerr.GridDensity(grid.kind, grid.axes, expected)) < 0.02


def test_invalid_sampling_requests(arm):
    grid = kinerr.make_orientation_grid(8)
    with pytest.raises(kinerr.InvalidInput):
        kinerr.monte_carlo(arm, grid, samples=0)
    with pytest.raises(kinerr.InvalidInput):
        kinerr.brute_force(arm, grid, samples_per_factor=0)
    with pytest.raises(kinerr.ResourceLimit):
        kinerr.brute_force(kinerr.paper_chain(0.1, 20), grid, samples_per_factor=60)
    with pytest.raises(TypeError):
        kinerr.monte_carlo(arm, [1, 2])
