"""SE(2) elements, joint error models, chains, factors, grids and exceptions through the bindings,
checked against independent numpy computations."""

import copy
import math
import pickle

import numpy as np
import pytest

import kinerr

# Round-off of a few double operations (matrix products of unit-size entries, sums of ~100 terms).
ROUND_OFF = 1e-12


def test_se2_group_law_is_the_matrix_product():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = kinerr.SE2(*rng.uniform(-3, 3, 3))
        b = kinerr.SE2(*rng.uniform(-3, 3, 3))
        np.testing.assert_allclose((a * b).matrix(), a.matrix() @ b.matrix(), atol=ROUND_OFF)
        np.testing.assert_allclose((a * a.inverse()).matrix(), np.eye(3), atol=ROUND_OFF)
        q = rng.uniform(-1, 1, 2)
        np.testing.assert_allclose(a.act(q), (a.matrix() @ np.append(q, 1.0))[:2], atol=ROUND_OFF)
    g = kinerr.SE2.from_polar(2.0, 0.5, 4.0)
    assert g.r == pytest.approx(2.0) and g.phi == pytest.approx(0.5)
    assert g.theta == pytest.approx(4.0 - 2 * math.pi)  # wrapped to [-pi, pi)
    assert kinerr.SE2.from_matrix(g.matrix()).theta == pytest.approx(g.theta)
    np.testing.assert_array_equal(kinerr.SE2.translation(1.5, -2).translation_vector(), [1.5, -2])
    assert pickle.loads(pickle.dumps(g)).x == g.x
    assert "SE2(x=" in repr(g)


def test_wrap_angle_vectorised():
    angles = np.array([-4.0, -math.pi, 0.0, math.pi, 7.0])
    wrapped = kinerr.wrap_angle(angles)
    assert isinstance(wrapped, np.ndarray)
    np.testing.assert_allclose(wrapped, (angles + math.pi) % (2 * math.pi) - math.pi, atol=ROUND_OFF)
    assert isinstance(kinerr.wrap_angle(1.0), float)


def wrapped_normal_pdf(e, s):
    """Independent reference: the wrapped sum of N(0, s^2) densities."""
    k = np.arange(-20, 21)[:, None]
    return np.exp(-((e + 2 * np.pi * k) ** 2) / (2 * s * s)).sum(axis=0) / (s * np.sqrt(2 * np.pi))


def test_wrapped_normal_conventions():
    e = np.linspace(-math.pi, math.pi, 201)
    standard = kinerr.WrappedNormal.standard(0.7)
    paper = kinerr.WrappedNormal.paper_eq9(0.1)
    np.testing.assert_allclose(standard.pdf(e), wrapped_normal_pdf(e, 0.7), rtol=1e-10)
    # eq. 9's sigma2 is a wrapped normal of variance 2 sigma2 (docs/conventions.md, section 5).
    assert paper.stddev == pytest.approx(math.sqrt(0.2))
    np.testing.assert_allclose(paper.pdf(e), wrapped_normal_pdf(e, math.sqrt(0.2)), rtol=1e-10)
    n = np.arange(-6, 7)
    np.testing.assert_allclose(paper.fourier_coefficients(6), np.exp(-(n**2) * 0.1), atol=ROUND_OFF)
    np.testing.assert_allclose(standard.fourier_coefficients(6), np.exp(-(n**2) * 0.49 / 2),
                               atol=ROUND_OFF)
    # c_n by the midpoint rule on 4096 points (exact for these band-limited-to-round-off sums).
    grid = -math.pi + (np.arange(4096) + 0.5) * 2 * math.pi / 4096
    for k in (1, 3):
        numeric = (standard.pdf(grid) * np.exp(1j * k * grid)).sum() * 2 * math.pi / 4096
        assert abs(numeric - standard.fourier_coefficient(k)) < 1e-10
    u = np.array([0.1, 0.5, 0.9])
    np.testing.assert_allclose(standard.cdf(standard.quantile(u)), u, atol=1e-12)
    assert standard.convention == kinerr.WrappedNormal.Convention.standard
    assert paper.describe()["convention"] == "paper_eq9"


def test_samples_are_seeded_and_distributed():
    model = kinerr.WrappedNormal.standard(0.3)
    a = model.sample(200_000, seed=5)
    np.testing.assert_array_equal(a, model.sample(200_000, seed=5))
    assert not np.array_equal(a, model.sample(200_000, seed=6))
    assert a.min() >= -math.pi and a.max() < math.pi
    # Mean and variance within 5 standard errors (wrapping is negligible at s = 0.3).
    assert abs(a.mean()) < 5 * 0.3 / math.sqrt(a.size)
    assert abs(a.var() - 0.09) < 5 * 0.09 * math.sqrt(2 / a.size)


def test_chain_and_factors():
    joint = kinerr.WrappedNormal.paper_eq9(0.1)
    arm = kinerr.SE2Chain([kinerr.SE2Link(1.0, math.pi / 6, joint)] * 3)
    assert len(arm) == 3 and arm.reach() == 3.0
    nominal = arm.nominal_end_pose()
    # Independent reference: the product of homogeneous matrices R(30 deg) T(1), three times.
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    link = np.array([[c, -s, c], [s, c, s], [0, 0, 1]])
    np.testing.assert_allclose(nominal.matrix(), np.linalg.matrix_power(link, 3), atol=ROUND_OFF)
    assert arm.end_pose([0.0, 0.0, 0.0]).x == pytest.approx(nominal.x)
    assert arm.links[0].joint_error.describe() == joint.describe()
    factors = kinerr.factorize(arm)
    assert len(factors) == 6  # R T R T R T
    assert [f.deterministic() for f in factors] == [False, True] * 3
    pairs = factors[0].enumerate(10)
    assert len(pairs) == 10 and sum(w for _, w in pairs) == pytest.approx(1.0)
    assert factors[0].orientation_coefficient(2) == pytest.approx(np.exp(2j * math.pi / 6 - 0.4))
    with pytest.raises(kinerr.InvalidInput) as raised:
        kinerr.factorize(kinerr.SE2Chain([kinerr.SE2Link(-1.0)]))
    assert raised.value.field == "links[0].length"
    assert arm.describe()["links"][0]["length"] == 1.0
    exact = kinerr.SE2Link(2.0, 0.1)
    assert exact.joint_error is None


def test_grid_values_are_views_shaped_like_the_axes():
    grid = kinerr.make_cartesian_grid(-1.0, 1.0, 4)
    assert grid.shape == (4, 4) and grid.kind == kinerr.GridKind.cartesian_xy
    x, y = grid.axis_values
    np.testing.assert_allclose(x, [-0.75, -0.25, 0.25, 0.75])
    values = grid.values
    values[1, 2] = 3.0  # writes through the view
    assert grid.values[1, 2] == 3.0
    del grid
    assert values[1, 2] == 3.0  # the view keeps the density alive
    polar = kinerr.make_polar_grid(0.05, 0.1, 10, 8)
    polar.values = np.ones((10, 8))
    # Annular sectors r dr dphi: the mass of 1 over r < 1 is the disc's area.
    assert kinerr.total_mass(polar) == pytest.approx(math.pi)
    assert (polar.values * polar.cell_measures()).sum() == pytest.approx(math.pi)
    with pytest.raises(kinerr.InvalidInput):
        polar.values = np.ones((8, 10))
    duplicate = copy.deepcopy(polar)
    duplicate.values[0, 0] = 5.0
    assert polar.values[0, 0] == 1.0
    assert kinerr.l1_distance(polar, duplicate) == pytest.approx(4.0 * polar.cell_measures()[0, 0])
    with pytest.raises(kinerr.InvalidInput):
        kinerr.l1_distance(polar, kinerr.make_polar_grid(0.05, 0.1, 10, 9))
    polar.parameters = {"note": "unit density", "n": 3, "nested": [1.5, None, True]}
    assert polar.parameters == {"note": "unit density", "n": 3, "nested": [1.5, None, True]}
    sidecar = kinerr.density_sidecar(polar, {"run": "t"})
    assert sidecar["shape"] == [10, 8] and sidecar["run"] == "t"


def test_grid_from_axes_and_values(tmp_path):
    axes = [kinerr.Axis("theta", "rad", -math.pi + math.pi / 8, math.pi / 4, 8)]
    density = kinerr.GridDensity(kinerr.GridKind.orientation, axes, np.full(8, 1 / (2 * math.pi)),
                                 method="exact")
    assert kinerr.total_mass(density) == pytest.approx(1.0)
    kinerr.write_density(tmp_path / "flat", density)
    np.testing.assert_array_equal(np.load(tmp_path / "flat.npy"), density.values)
    with pytest.raises(kinerr.InvalidInput) as raised:
        kinerr.Axis("x", "m", 0.0, -1.0, 3)
    assert str(raised.value) == "x.step: must be finite and > 0"
    with pytest.raises(kinerr.ResourceLimit):
        kinerr.make_cartesian_grid(-1.0, 1.0, 1 << 15)  # 2^30 values > MAX_GRID_VALUES
    with pytest.raises(kinerr.OutputError):
        kinerr.write_density(tmp_path / "flat.npy" / "inside-a-file", density)


def test_exceptions_carry_the_message_and_fields():
    with pytest.raises(ValueError) as raised:
        kinerr.WrappedNormal.standard(float("nan"))
    assert isinstance(raised.value, kinerr.InvalidInput)
    assert str(raised.value).startswith(raised.value.field + ": ")
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr.parse_run_config("name: x\nbogus: 1\n", "arm.yaml")
    assert raised.value.file == "arm.yaml" and str(raised.value).startswith("arm.yaml: ")
    with pytest.raises(TypeError):
        kinerr.SE2SpectrumPlan(4, kinerr.RadialQuadrature.paper_uniform(0.2, 10)).position_row(3)
