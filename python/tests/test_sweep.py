"""kinerr.sweep: a Run with a sweep section evaluated at every pose, as `kinerr sweep` does (the
CLI equality of the examples is test_examples_parity.py), its table as pandas, and the workspace
picture on Agg, checked through its artists' data against the result (not pixels)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import kinerr  # noqa: E402
import kinerr.plotting as kp  # noqa: E402
from kinerr import config as kc  # noqa: E402


def run(**sweep):
    return kc.Run(
        name="ws", units=kc.Units(length="m", angle="deg"),
        chain=kc.Chain(links=[kc.Link(length=1.0, joint_error=kc.WrappedNormal(stddev=4))] * 2),
        fourier=kc.Fourier(band_limit=16, p_grid=kc.GaussLegendre(p_max=40, panels=6)),
        grids=kc.Grids(orientation=kc.Orientation(count=4)),
        queries=kc.Queries(eps=[0.1, 0.2], radii=[0.5, 0.9], hdr=[]),
        sweep=kc.Sweep(**sweep))


@pytest.fixture(scope="module")
def result():
    return kinerr.sweep(run(grid=[[0, 0, 1], [-120, 120, 5]]))


def test_table(result):
    assert len(result) == 5 and result.worst_pose in range(5)
    assert result.columns[:3] == ["pose", "joint_1", "joint_2"]
    assert np.array_equal(result.column("pose"), np.arange(5))
    assert np.allclose(result.column("joint_2"), [-120, -60, 0, 60, 120])  # the angle unit
    # Each pose's target is its own nominal tool point: the 2R arm's forward kinematics.
    q2 = np.radians([-120, -60, 0, 60, 120])
    assert np.allclose(result.column("x0"), 1 + np.cos(q2), atol=1e-12)
    assert np.allclose(result.column("y0"), np.sin(q2), atol=1e-12)
    p = result.column("p_eps_0.1")
    assert result.picture_column == "p_eps_0.1" and not result.worse_is_larger
    assert p[result.worst_pose] == p.min() and p.min() < p.max()
    # Mirror poses (q2 and -q2) spread alike: the worst is one of a pair or the straight arm.
    assert np.allclose(p, p[::-1], rtol=1e-9)
    assert result.sidecar()["worst_pose"] == {"pose": result.worst_pose, "by": "p_eps_0.1"}
    with pytest.raises(KeyError, match="no column 'p_eps_9'"):
        result.column("p_eps_9")


def test_fixed_sweep_argument_equals_the_section(result):
    base = run(grid=[[0, 0, 1], [0, 0, 1]])
    again = kinerr.sweep(base, kc.Sweep(grid=[[0, 0, 1], [-120, 120, 5]]))
    assert np.array_equal(again.values, result.values)
    assert base.sweep.grid == [[0, 0, 1], [0, 0, 1]]  # the Run given is not changed


def test_to_pandas(result):
    pd = pytest.importorskip("pandas")
    frame = result.to_pandas()
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == result.columns
    assert frame["pose"].dtype == np.int64 and frame.shape == (5, len(result.columns))
    assert np.array_equal(frame["radius_0.9"].to_numpy(), result.column("radius_0.9"))


def test_plot_workspace_artists(result):
    fig, ax = plt.subplots()
    assert kp.plot_workspace(result, ax=ax) is ax
    points, ring = ax.collections[0], ax.collections[1]
    assert np.array_equal(points.get_offsets(), np.c_[result.column("x0"), result.column("y0")])
    assert np.array_equal(np.asarray(points.get_array()), result.column("p_eps_0.1"))
    w = result.worst_pose
    assert np.array_equal(ring.get_offsets(), [[result.column("x0")[w], result.column("y0")[w]]])
    arm = ax.lines[0]
    assert np.allclose(np.c_[arm.get_xdata(), arm.get_ydata()], result.nominal_arm(w))
    assert np.allclose(arm.get_xdata()[-1], result.column("x0")[w])  # the arm ends at its point
    assert "p_eps_0.1" in ax.get_title()
    assert points.get_cmap().name == "viridis"  # a low probability (worse) is dark
    plt.close(fig)


def test_plot_workspace_by_radius():
    by_radius = kinerr.sweep(run(grid=[[0, 0, 1], [-90, 90, 3]],
                                 picture=kc.SweepPicture(radius=0.9)))
    assert by_radius.worse_is_larger and by_radius.picture_column == "radius_0.9"
    r = by_radius.column("radius_0.9")
    assert r[by_radius.worst_pose] == r.max()
    ax = kp.plot_workspace(by_radius, colorbar=False)
    assert np.array_equal(np.asarray(ax.collections[0].get_array()), r)
    assert ax.collections[0].get_cmap().name == "viridis_r"  # a large radius (worse) is dark
    plt.close(ax.figure)
    assert "<img" in by_radius._repr_html_()


def test_list_poses_and_fixed_target():
    fixed = run(list=[[0, 30], [10, -40]])
    # The target is pose 0's nominal tool point (1 + cos 30 deg, sin 30 deg); pose 1's lies
    # 0.83 m away, so its P(|x - x0| < 0.1) is near zero.
    target = kc.Target(x=1 + np.cos(np.radians(30)), y=0.5)
    fixed.queries = kc.Queries(eps=[0.1], radii=[], hdr=[], target=target)
    poses = kinerr.sweep(fixed)
    assert poses.config.kind == "list" and poses.config.fixed_target
    assert np.array_equal(poses.column("x0"), [target.x] * 2)
    assert np.allclose(poses.column("joint_2"), [30, -40])
    p = poses.column("p_eps_0.1")
    assert p[0] > 0.05 > abs(p[1]) and poses.worst_pose == 1


def test_sweep_needs_a_run_with_a_sweep():
    with pytest.raises(kinerr.ConfigError, match="run: must be a kinerr.config.Run"):
        kinerr.sweep({"sweep": {}})
    no_sweep = run(grid=[[0, 0, 1], [0, 0, 1]])
    no_sweep.sweep = None
    with pytest.raises(kinerr.ConfigError, match="sweep: missing"):
        kinerr.sweep(no_sweep)
    with pytest.raises(kinerr.ConfigError, match=r"sweep: unknown key \(allowed:"):
        run(grid=[[0, 0, 1], [0, 0, 1]]).to_run_config()  # kinerr run refuses a sweep
