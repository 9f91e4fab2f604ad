"""Acceptance: the Python results equal the C++ results bit for bit on the paper's case.

`kinerr run` (the C++ CLI) computes a reduced version of examples/paper-figure2.yaml and writes
every density as .npy; the same densities are then computed through the bindings, once by
running the same configuration and once assembled by hand from the building blocks, and compared
with np.array_equal (no tolerance).
"""

import math
import subprocess

import numpy as np
import pytest

import kinerr

# examples/paper-figure2.yaml (the paper's section 4: chain, M = 10, p_k = 0.2 k, k = 1..300) with
# fewer samples and smaller grids, so that the test takes a fraction of a second.
REDUCED_PAPER_CONFIG = """\
name: paper-reduced
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
fourier:
  band_limit: 10
  p_grid: {rule: paper_uniform, step: 0.2, count: 300}
methods:
  fourier: true
  brute_force: {samples_per_joint: 24}
  monte_carlo: {samples: 200000, seed: 1}
grids:
  cartesian: {x: [-3.2, 3.2], y: [-3.2, 3.2], count: 64}
  polar: {r_max: 3.2, r_count: 100, phi_count: 90}
  orientation: {count: 36}
  full: {x: [-3.2, 3.2], y: [-3.2, 3.2], count: 12, theta_count: 8}
outputs: {npy: true, png: false, report: false}
"""
METHODS = ("fourier", "brute_force", "monte_carlo")
GRIDS = ("cartesian", "polar", "orientation", "full")


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory, cli):
    """Runs the CLI once; returns (config path, {(method, grid): array from its .npy})."""
    work = tmp_path_factory.mktemp("cli")
    config = work / "paper-reduced.yaml"
    config.write_text(REDUCED_PAPER_CONFIG)
    subprocess.run([cli, "run", str(config), "--out", str(work / "out")], check=True,
                   capture_output=True, text=True)
    arrays = {(m, g): np.load(work / "out" / f"paper-reduced-{m}-{g}.npy") for m in METHODS for g in GRIDS}
    return config, arrays


def test_execute_run_equals_cli(cli_run):
    config_path, cli_arrays = cli_run
    result = kinerr.execute_run(kinerr.load_run_config(config_path))
    for (method, grid), expected in cli_arrays.items():
        values = result.density(method, grid).values
        assert values.shape == expected.shape, (method, grid)
        assert np.array_equal(values, expected), (method, grid)


def paper_arm_by_hand() -> kinerr.SE2Chain:
    """The paper's arm from the bindings' building blocks, with the angle converted as the
    configuration reader does (degrees times pi/180)."""
    joint = kinerr.WrappedNormal.paper_eq9(0.1)
    link = kinerr.SE2Link(length=1.0, nominal_angle=30 * (math.pi / 180), joint_error=joint)
    return kinerr.SE2Chain([link, link, link])


@pytest.mark.parametrize("arm", [paper_arm_by_hand(), kinerr.paper_chain(0.1)],
                         ids=["by_hand", "paper_chain"])
def test_building_blocks_equal_cli(cli_run, arm):
    _, cli_arrays = cli_run
    plan = kinerr.SE2SpectrumPlan(10, kinerr.RadialQuadrature.paper_uniform(0.2, 300))
    row = plan.position_row(arm)

    # Polar grid as the configuration defines it: r_j = (j + 1/2) r_max / r_count.
    dr = 3.2 / 100
    polar = kinerr.SE2PolarSynthesis(plan, kinerr.make_polar_grid(0.5 * dr, dr, 100, 90)).execute(row)
    assert np.array_equal(polar.values, cli_arrays[("fourier", "polar")])

    # Cartesian cell centres, radial table up to the farthest cell centre (as `kinerr run` does).
    cartesian_grid = kinerr.make_cartesian_grid(-3.2, 3.2, 64)
    x, y = cartesian_grid.axis_values
    r_max = max(math.hypot(u, v) for u in (x[0], x[-1]) for v in (y[0], y[-1]))
    cartesian = kinerr.SE2PositionDensity(plan, row, r_max).on_grid(cartesian_grid)
    assert np.array_equal(cartesian.values, cli_arrays[("fourier", "cartesian")])

    orientation = kinerr.orientation_marginal(plan.orientation_coefficients(arm),
                                              kinerr.make_orientation_grid(36))
    assert np.array_equal(orientation.values, cli_arrays[("fourier", "orientation")])

    plane = kinerr.make_cartesian_grid(-3.2, 3.2, 12)
    theta = kinerr.make_orientation_grid(8).axes[0]
    full_grid = kinerr.GridDensity(kinerr.GridKind.cartesian_xytheta, plane.axes + [theta])
    full = kinerr.full_density(plan, plan.full_spectrum(arm), full_grid)
    assert np.array_equal(full.values, cli_arrays[("fourier", "full")])

    # The samplers on the same grids, as `kinerr run` calls them: brute force over the chain's
    # factors, Monte Carlo through the chain (its direct joint draws).
    grids = [cartesian_grid, polar, kinerr.make_orientation_grid(36), full_grid]
    brute = kinerr.brute_force(kinerr.factorize(arm), grids, samples_per_factor=24)
    mc = kinerr.monte_carlo(arm, grids, samples=200000, seed=1)
    for name, b, m in zip(("cartesian", "polar", "orientation", "full"), brute, mc):
        assert np.array_equal(b.values, cli_arrays[("brute_force", name)]), name
        assert np.array_equal(m.values, cli_arrays[("monte_carlo", name)]), name


def test_error_messages_equal_cli(tmp_path, cli):
    """The CLI prints 'kinerr: ' + the message; Python raises the same message."""
    cases = {
        # unknown key -> ConfigError
        "unknown-key.yaml": (REDUCED_PAPER_CONFIG.replace("fourier: true", "fourier: true\n  exact: 1"),
                             kinerr.ConfigError),
        # malformed YAML -> ConfigError
        "malformed.yaml": ("name: [unclosed\n", kinerr.ConfigError),
        # 1e10 grid values -> ResourceLimit, raised when the run allocates its grids
        "huge.yaml": (REDUCED_PAPER_CONFIG.replace("count: 64", "count: 100000"), kinerr.ResourceLimit),
    }
    for file_name, (text, error_type) in cases.items():
        path = tmp_path / file_name
        path.write_text(text)
        cli_result = subprocess.run([cli, "run", str(path), "--out", str(tmp_path / "out")],
                                    capture_output=True, text=True)
        assert cli_result.returncode == 2, file_name
        with pytest.raises(error_type) as raised:
            kinerr.execute_run(kinerr.load_run_config(path))
        assert cli_result.stderr == f"kinerr: {raised.value}\n", file_name
        assert not (tmp_path / "out").exists()
