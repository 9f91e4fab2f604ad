"""Joint error families and link errors through the bindings, against closed forms."""

import math

import numpy as np
import pytest
import scipy.special
import scipy.stats

import kinerr

N = np.arange(-8, 9)
E = np.linspace(-math.pi, math.pi, 181, endpoint=False)
# A few double operations; the recurrences and sums involved are accurate to round-off.
ROUND_OFF = 1e-12


def coefficients(model):
    return np.array([model.fourier_coefficient(int(n)) for n in N])


def test_von_mises():
    model = kinerr.VonMises(4.0)
    np.testing.assert_allclose(model.pdf(E), np.exp(4.0 * np.cos(E)) / (2 * np.pi * scipy.special.i0(4.0)),
                               rtol=1e-12)
    np.testing.assert_allclose(coefficients(model), scipy.special.iv(np.abs(N), 4.0) / scipy.special.i0(4.0),
                               atol=ROUND_OFF)
    assert model.kappa == 4.0 and kinerr.VonMises.MAX_KAPPA == 1e10
    with pytest.raises(kinerr.InvalidInput):
        kinerr.VonMises(-1.0)


def test_uniform_backlash_and_wrapped_cauchy():
    w = 0.4
    backlash = kinerr.UniformBacklash(w)
    np.testing.assert_allclose(coefficients(backlash), np.sinc(N * w / 2 / np.pi), atol=ROUND_OFF)
    assert backlash.pdf(0.1) == pytest.approx(1 / w) and backlash.pdf(0.3) == 0.0
    cauchy = kinerr.WrappedCauchy.from_scale(0.3)
    assert cauchy.rho == pytest.approx(math.exp(-0.3)) and cauchy.scale == 0.3
    np.testing.assert_allclose(coefficients(cauchy), cauchy.rho ** np.abs(N), atol=ROUND_OFF)
    rho = 0.6
    np.testing.assert_allclose(kinerr.WrappedCauchy.from_rho(rho).pdf(E),
                               (1 - rho**2) / (2 * np.pi * (1 + rho**2 - 2 * rho * np.cos(E))), rtol=1e-12)


def test_shift_mixture_empirical():
    base = kinerr.WrappedNormal.standard(0.2)
    shifted = kinerr.ShiftedAngleError(base, 0.5)
    np.testing.assert_allclose(coefficients(shifted), np.exp(1j * N * 0.5) * coefficients(base),
                               atol=ROUND_OFF)
    assert shifted.offset == 0.5 and shifted.base.describe() == base.describe()
    other = kinerr.VonMises(2.0)
    mixture = kinerr.MixtureAngleError([(0.25, base), (0.75, other)])
    np.testing.assert_allclose(coefficients(mixture), 0.25 * coefficients(base) + 0.75 * coefficients(other),
                               atol=ROUND_OFF)
    assert [w for w, _ in mixture.components] == [0.25, 0.75]
    with pytest.raises(kinerr.InvalidInput):
        kinerr.MixtureAngleError([(0.5, base)])
    samples = np.random.default_rng(2).normal(0.1, 0.2, 50)
    h = 0.05
    empirical = kinerr.EmpiricalAngleError(samples, bandwidth=h)
    expected = np.exp(1j * np.outer(N, samples)).mean(axis=1) * np.exp(-(N**2) * h * h / 2)
    np.testing.assert_allclose(coefficients(empirical), expected, atol=ROUND_OFF)
    assert not empirical.bandwidth_from_rule
    by_rule = kinerr.EmpiricalAngleError(samples)
    assert by_rule.bandwidth_from_rule
    assert by_rule.bandwidth == pytest.approx(kinerr.EmpiricalAngleError.silverman_bandwidth(samples))


def test_angle_error_quadrature():
    model = kinerr.VonMises(9.0)
    rule = kinerr.angle_error_quadrature(model, 0.1)
    assert rule.weights.sum() == pytest.approx(1.0, abs=ROUND_OFF)
    # E[e^{i e}] = c_1 (the rule resolves the density: panels narrower than its width 1/3).
    assert (rule.weights * np.exp(1j * rule.nodes)).sum() == pytest.approx(model.fourier_coefficient(1), abs=1e-12)
    assert rule.max_abs() <= rule.support_bound


def test_length_error_on_a_spinning_link():
    # A unit link with a full-circle joint range (c_n = 0 for n != 0) and a normal length error:
    # the end point is uniform in angle at radius 1 + delta, so p(r, phi) = N(r - 1; s^2) / (2 pi r).
    s = 0.1
    link = kinerr.SE2Link(1.0, 0.0, kinerr.UniformBacklash(2 * math.pi),
                          length_error=kinerr.NormalLengthError(s))
    assert link.length_error.stddev == s
    arm = kinerr.SE2Chain([link])
    plan = kinerr.SE2SpectrumPlan(4, kinerr.RadialQuadrature.gauss_legendre(80.0, 40, 12))
    grid = kinerr.make_polar_grid(0.6, 0.02, 41, 12)
    density = kinerr.SE2PolarSynthesis(plan, grid).execute(plan.position_row(arm))
    r, _ = density.axis_values
    expected = scipy.stats.norm.pdf(r - 1.0, scale=s) / (2 * np.pi * r)
    # The p cut-off at 80 leaves exp(-(80 s)^2 / 2) ~ 1e-14 of the Gaussian's transform; the
    # length-error transform's own quadrature is accurate to ~1e-12.
    np.testing.assert_allclose(density.values, np.repeat(expected[:, None], 12, axis=1), atol=1e-9)
    np.testing.assert_allclose(kinerr.NormalLengthError(s).pdf([0.0, s]),
                               scipy.stats.norm.pdf([0.0, s], scale=s), rtol=1e-12)
    assert kinerr.UniformLengthError(0.2).support() == (-0.1, 0.1)


def test_end_frame_errors_and_tool_frame():
    frames = kinerr.FrameErrorSamples([kinerr.SE2(0.0, 0.0, 0.3), kinerr.SE2(0.0, 0.0, -0.1)])
    arm = kinerr.SE2Chain([kinerr.SE2Link(1.0, 0.2, kinerr.WrappedNormal.standard(0.1),
                                          end_frame_error=frames)])
    plan = kinerr.SE2SpectrumPlan(6, kinerr.RadialQuadrature.paper_uniform(0.5, 20))
    n = np.arange(-6, 7)
    # theta = 0.2 + e + (0.3 or -0.1, each with probability 1/2).
    expected = np.exp(1j * n * 0.2 - n**2 * 0.01 / 2) * (np.exp(0.3j * n) + np.exp(-0.1j * n)) / 2
    np.testing.assert_allclose(plan.orientation_coefficients(arm), expected, atol=ROUND_OFF)
    assert len(kinerr.make_frame_error_factors(frames)) == 1
    # g = g_nom c_1 ... c_K: the orientation coefficients factor as e^{i n theta_nom} E[e^{i n theta_c}].
    nominal, factors = kinerr.factorize_tool_frame(arm)
    assert nominal.theta == pytest.approx(arm.nominal_end_pose().theta)
    np.testing.assert_allclose(np.exp(1j * n * nominal.theta) * plan.orientation_coefficients(factors),
                               expected, atol=1e-12)
    weighted = kinerr.make_weighted_elements_factor([kinerr.SE2(1, 0, 0.5), kinerr.SE2(0, 1, -0.5)],
                                                    [0.3, 0.7])
    assert weighted.orientation_coefficient(2) == pytest.approx(0.3 * np.exp(1j) + 0.7 * np.exp(-1j))
    rotation = kinerr.make_conjugated_rotation(kinerr.SE2(1.0, 0.0, 0.0), kinerr.VonMises(50.0))
    assert rotation.orientation_coefficient(1) == pytest.approx(kinerr.VonMises(50.0).fourier_coefficient(1))
    with pytest.raises(kinerr.InvalidInput):
        kinerr.FrameErrorSamples([])
