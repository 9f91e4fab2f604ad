"""The Fourier method through the bindings: quadratures, spectra, syntheses, Bessel functions,
checked against closed forms, scipy and the relations between the marginals."""

import math

import numpy as np
import pytest
import scipy.special

import kinerr

M = 10
SIGMA2 = 0.1


@pytest.fixture(scope="module")
def arm():
    return kinerr.paper_chain(SIGMA2)


@pytest.fixture(scope="module")
def plan():
    return kinerr.SE2SpectrumPlan(M, kinerr.RadialQuadrature.paper_uniform(0.2, 300))


def test_quadratures():
    paper = kinerr.RadialQuadrature.paper_uniform(0.2, 300)
    np.testing.assert_allclose(paper.nodes, 0.2 * np.arange(1, 301))
    np.testing.assert_allclose(paper.weights, 0.2 * paper.nodes)
    assert paper.rule == "paper_uniform" and len(paper) == 300 and paper.pmax() == pytest.approx(60)
    gl = kinerr.RadialQuadrature.gauss_legendre(10.0, 4, 8)
    # 8 nodes per panel integrate polynomials up to degree 15 exactly: int_0^10 p^4 p dp = 10^6/6.
    assert (gl.weights * gl.nodes**4).sum() == pytest.approx(1e6 / 6, rel=1e-13)
    custom = kinerr.RadialQuadrature([0.5, 1.0], [0.1, 0.2], parameters={"why": "test"})
    assert custom.rule == "custom" and custom.parameters == {"why": "test"}
    with pytest.raises(kinerr.InvalidInput):
        kinerr.RadialQuadrature([0.5], [0.1, 0.2])


def test_bessel_table_against_scipy_and_single_values():
    x = np.concatenate([np.linspace(-30.0, 200.0, 777), [0.0, 1e-300, 8.0, 25.0]])
    table = kinerr.bessel_j_table(12, x)
    assert table.shape == (13, x.size)
    np.testing.assert_allclose(table, scipy.special.jv(np.arange(13)[:, None], x[None, :]), atol=1e-13)
    np.testing.assert_allclose(table[:, 5], kinerr.bessel_j_orders(12, x[5]), rtol=0, atol=2e-15)
    with pytest.raises(kinerr.InvalidInput):
        kinerr.bessel_j_table(-1, x)
    with pytest.raises(kinerr.InvalidInput):
        kinerr.bessel_j_table(3, np.array([1.0, np.nan]))


def test_bessel_against_scipy():
    x = np.linspace(0.0, 80.0, 321)
    for n in (0, 1, 5, -3, 30):
        np.testing.assert_allclose(kinerr.bessel_j(n, x), scipy.special.jv(n, x), atol=1e-13)
    np.testing.assert_allclose(kinerr.bessel_j_orders(12, 7.5), scipy.special.jv(np.arange(13), 7.5),
                               atol=1e-14)


def test_iur_is_a_unitary_homomorphism():
    g1, g2 = kinerr.SE2(0.3, -0.2, 0.7), kinerr.SE2(-0.1, 0.4, -1.2)
    p, band = 2.0, 40  # p r <= 1.5 << 40: the central block is unaffected by truncation
    u1, u2, u12 = (kinerr.se2_iur(g, p, band) for g in (g1, g2, g1 * g2))
    centre = slice(band - 10, band + 11)
    np.testing.assert_allclose((u1 @ u2)[centre, centre], u12[centre, centre], atol=1e-12)
    np.testing.assert_allclose((u1 @ u1.conj().T)[centre, centre], np.eye(21), atol=1e-12)


def test_fixed_factor_transform_is_the_iur_of_the_inverse(plan):
    h = kinerr.SE2(0.8, 0.3, 0.4)
    factor = kinerr.make_fixed_transform(h)
    k = 17
    np.testing.assert_allclose(factor.fourier_matrix(plan, k),
                               kinerr.se2_iur(h.inverse(), plan.nodes[k], M), atol=1e-12)


def test_orientation_coefficients_closed_form(arm, plan):
    # theta_ee = sum of the three joint angles: E[e^{i n theta}] = e^{i n pi/2} (e^{-n^2 sigma2})^3.
    n = np.arange(-M, M + 1)
    expected = np.exp(1j * n * math.pi / 2 - 3 * n**2 * SIGMA2)
    np.testing.assert_allclose(plan.orientation_coefficients(arm), expected, atol=1e-14)
    grid = kinerr.make_orientation_grid(72)
    marginal = kinerr.orientation_marginal(plan.orientation_coefficients(arm), grid)
    (theta,) = grid.axis_values
    # The sum of three independent wrapped normals of variance 2 sigma2 each: variance 6 sigma2.
    k = np.arange(-10, 11)[:, None]
    reference = np.exp(-((theta - math.pi / 2 + 2 * np.pi * k) ** 2) / (12 * SIGMA2)).sum(0) / math.sqrt(
        12 * math.pi * SIGMA2)
    # Truncating at |n| <= 10 drops terms below e^{-3 * 121 * 0.1} = 2e-16.
    np.testing.assert_allclose(marginal.values, reference, atol=1e-13)


def test_polar_density_mass_and_point_evaluation(arm, plan):
    row = plan.position_row(arm)
    assert row.shape == (300, 2 * M + 1) and row.dtype == np.complex128
    dr = 0.02
    grid = kinerr.make_polar_grid(0.5 * dr, dr, 175, 180)
    polar = kinerr.SE2PolarSynthesis(plan, grid).execute(row)
    assert polar.values.shape == (175, 180) and polar.method == "fourier"
    # The paper's p-grid shifts the density by -dp^2/(24 pi) (docs/conventions.md, section 6):
    # over the disc r < 3.5, which holds the whole arm, the mass is 1 - 3.5^2 dp^2 / 24. The
    # cut-off's ringing outside the disc is 7e-4 (measured with the end-corrected trapezoid rule).
    assert kinerr.total_mass(polar) == pytest.approx(1 - 3.5**2 * 0.04 / 24, abs=2e-3)
    # The same density at the same points through the radial table (Lagrange interpolation,
    # error ~5e-11 relative to sum |mu_k a_k| ~ 1) and directly.
    function = kinerr.SE2PositionDensity(plan, row, r_max=3.5)
    r, phi = grid.axis_values
    rr, pp = np.meshgrid(r[::7], phi[::9], indexing="ij")
    np.testing.assert_allclose(function(rr * np.cos(pp), rr * np.sin(pp)), polar.values[::7, ::9],
                               atol=1e-9)
    np.testing.assert_allclose(function.direct(rr * np.cos(pp), rr * np.sin(pp)),
                               polar.values[::7, ::9], atol=1e-12)
    assert isinstance(function(2.0, 1.0), float)


def test_full_density_marginalises_to_the_position_density(arm, plan):
    spectrum = plan.full_spectrum(arm)
    assert spectrum.shape == (300, 2 * M + 1, 2 * M + 1)
    # Row m = 0 of the full spectrum is the propagated position row.
    np.testing.assert_allclose(spectrum[:, M, :], plan.position_row(arm), atol=1e-14)
    plane = kinerr.make_cartesian_grid(-3.0, 3.0, 10)
    theta_count = 2 * M + 4  # > 2M: the uniform theta sum of e^{-i m theta} vanishes for 0 < |m| <= M
    theta = kinerr.make_orientation_grid(theta_count).axes[0]
    grid = kinerr.GridDensity(kinerr.GridKind.cartesian_xytheta, plane.axes + [theta])
    full = kinerr.full_density(plan, spectrum, grid)
    integrated = full.values.sum(axis=2) * theta.step
    position = kinerr.SE2PositionDensity(plan, plan.position_row(arm), r_max=4.3).on_grid(plane)
    np.testing.assert_allclose(integrated, position.values, atol=1e-9)
    with pytest.raises(kinerr.InvalidInput):
        kinerr.full_density(plan, spectrum[:, :-1, :-1], grid)
