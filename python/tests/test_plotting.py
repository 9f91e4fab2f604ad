"""kinerr.plotting on the Agg backend: each helper draws on the given axes and returns them; the
checks are on the artists and their data (what is drawn where), not on pixels."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import kinerr  # noqa: E402
import kinerr.plotting as kp  # noqa: E402
from kinerr import config as kc  # noqa: E402


@pytest.fixture(scope="module")
def result():
    run = kc.Run(
        name="plots", units=kc.Units(length="m", angle="deg"),
        chain=kc.Chain(links=[kc.Link(length=1.0, nominal_angle=30,
                                      joint_error=kc.WrappedNormal(stddev=8))] * 2),
        fourier=kc.Fourier(band_limit=30, p_grid=kc.GaussLegendre(p_max=40, panels=8)),
        methods=kc.Methods(monte_carlo=kc.MonteCarlo(samples=20000, seed=2)),
        grids=kc.Grids(cartesian=kc.Cartesian(x=[-0.5, 2.0], y=[0.0, 2.5], count=30),
                       polar=kc.Polar(r_max=2.2, r_count=20, phi_count=24),
                       orientation=kc.Orientation(count=36)),
        queries=kc.Queries(eps=0.2, hdr=[0.5, 0.9], radii=[], hdr_grid=41),
        outputs=kc.Outputs(npy=False, png=False, report=False))
    return kc.execute(run)


def test_position_density_with_arm_and_hdr(result):
    fig, ax = plt.subplots()
    d = result.density("fourier", "cartesian")
    assert kp.position_density(d, ax=ax, chain=result.config.chain, hdr=result.queries.hdr) is ax
    mesh = ax.collections[0]
    assert np.array_equal(np.asarray(mesh.get_array()).reshape(30, 30), d.values)
    arm = ax.lines[0]
    assert np.allclose(np.c_[arm.get_xdata(), arm.get_ydata()],
                       np.asarray(kinerr.nominal_arm(result.config.chain)))
    assert arm.get_xdata()[0] == 0.0 and np.isclose(arm.get_xdata()[-1], np.cos(np.pi / 6) + np.cos(np.pi / 3))
    # The contour labels (clabel texts) name the regions' probabilities, one label per level at
    # least; the levels themselves are the answers' (the contour set is not an artist of
    # ax.collections on every matplotlib version, the labels are ax.texts on all).
    labels = {t.get_text() for t in ax.texts}
    assert labels == {"50 %", "90 %"}
    assert ax.get_xlabel() == "x [m]"
    plt.close(fig)


def test_position_density_polar(result):
    fig, ax = plt.subplots()
    d = result.density("fourier", "polar")
    kp.position_density(d, ax=ax, colorbar=False)
    X, Y, P = kp.density_xy(d)
    assert P.shape == (20, 25) and np.array_equal(P[:, :24], d.values)
    assert np.allclose(np.hypot(X[:, 0], Y[:, 0]), d.axis_values[0])
    plt.close(fig)


def test_orientation_marginal(result):
    fig, ax = plt.subplots()
    d = result.density("fourier", "orientation")
    assert kp.orientation_marginal(d, ax=ax) is ax
    line = ax.lines[0]
    assert np.allclose(line.get_xdata(), np.degrees(d.axis_values[0]))
    assert np.allclose(line.get_ydata(), d.values * np.pi / 180)  # per degree
    plt.close(fig)


def test_monte_carlo_vs_fourier(result):
    fig, axes = plt.subplots(1, 2)
    drawn = kp.monte_carlo_vs_fourier(result, "cartesian", ax=axes)
    assert list(drawn) == list(axes)
    assert [a.get_title() for a in axes] == ["Fourier", "Monte Carlo"]
    f, m = (np.asarray(a.collections[0].get_array()).reshape(30, 30) for a in axes)
    assert np.array_equal(f, result.density("fourier", "cartesian").values)
    assert np.array_equal(m, result.density("monte_carlo", "cartesian").values)
    assert axes[0].collections[0].get_clim() == axes[1].collections[0].get_clim()
    plt.close(fig)
    fig, ax = plt.subplots()
    assert kp.monte_carlo_vs_fourier(result, "orientation", ax=ax) is ax
    assert [line.get_label() for line in ax.lines] == ["Fourier", "Monte Carlo"]
    plt.close(fig)


def test_wrong_grid_is_refused(result):
    with pytest.raises(ValueError, match="position density"):
        kp.position_density(result.density("fourier", "orientation"))
