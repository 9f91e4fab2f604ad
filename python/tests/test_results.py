"""Results as Python users expect: typed query answers with their Monte Carlo counterparts, a
pandas table of them, the report equal to the CLI's NAME-report.json, the error estimate, and the
notebook views (_repr_html_ with a summary table and a PNG thumbnail)."""

import base64
import json
import math
import subprocess

import numpy as np
import pytest

import kinerr
from kinerr import config as kc

# A small arm with queries and Monte Carlo (the CLI reads the same keys from YAML below).
YAML = """\
name: small-queries
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 6}}
    - {length: 0.8, nominal_angle: 40, joint_error: {family: von_mises, stddev: 5}}
fourier:
  band_limit: 40
  p_grid: {rule: gauss_legendre, p_max: 60, panels: 10, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 40000, seed: 3}
grids:
  cartesian: {x: [-0.5, 1.5], y: [0.5, 2.5], count: 40}
  orientation: {count: 36}
queries:
  eps: [0.1, 0.3]
  delta: [10]
  radii: [0.5, 0.9]
  hdr: [0.5, 0.9]
  hdr_grid: 61
outputs: {npy: false, png: false, report: true}
"""


def small_run() -> kc.Run:
    return kc.Run(
        name="small-queries", units=kc.Units(length="m", angle="deg"),
        chain=kc.Chain(links=[
            kc.Link(length=1.0, nominal_angle=30, joint_error=kc.WrappedNormal(stddev=6)),
            kc.Link(length=0.8, nominal_angle=40, joint_error=kc.VonMises(stddev=5))]),
        fourier=kc.Fourier(band_limit=40, p_grid=kc.GaussLegendre(p_max=60, panels=10, order=10)),
        methods=kc.Methods(fourier=True, monte_carlo=kc.MonteCarlo(samples=40000, seed=3)),
        grids=kc.Grids(cartesian=kc.Cartesian(x=[-0.5, 1.5], y=[0.5, 2.5], count=40),
                       orientation=kc.Orientation(count=36)),
        queries=kc.Queries(eps=[0.1, 0.3], delta=[10], radii=[0.5, 0.9], hdr=[0.5, 0.9],
                           hdr_grid=61),
        outputs=kc.Outputs(npy=False, png=False, report=True))


@pytest.fixture(scope="module")
def result():
    return kc.execute(small_run())


def test_objects_read_as_the_yaml():
    assert small_run().to_tree() == __import__("yaml").safe_load(YAML)


def test_report_equals_the_clis(result, cli, tmp_path):
    path = tmp_path / "small.yaml"
    path.write_text(YAML)
    subprocess.run([cli, "run", str(path), "--out", str(tmp_path)], check=True,
                   capture_output=True)
    text = (tmp_path / "small-queries-report.json").read_text()
    ours = kinerr._core._result_report_text(result)
    # Equal but for the wall times: replace every "seconds" value and compare the text.
    def untimed(t):
        import re

        return re.sub(r'("seconds": )(\{[^}]*\}|[-0-9.e+]+)', r"\1T", t)

    assert untimed(ours) == untimed(text)
    assert result.report() == json.loads(ours)


def test_queries_are_typed_with_monte_carlo(result):
    q = result.queries
    assert [d.eps for d in q.disc] == [0.1, 0.3]
    assert [(j.eps, j.delta) for j in q.joint] == [(0.1, math.radians(10)), (0.3, math.radians(10))]
    assert [r.probability for r in q.radii] == [0.5, 0.9]
    assert [h.probability for h in q.hdr] == [0.5, 0.9]
    assert q.moments.covariance.shape == (2, 2)
    assert q.monte_carlo is not None and q.monte_carlo.samples == 40000
    report = result.report()["queries"]
    assert [d.probability for d in q.disc] == [e["probability"] for e in report["disc"]]
    # Fourier against its own Monte Carlo: |z| below 4.0 for the 6 probabilities (a family-wise
    # 1e-3 two-sided bound under the normal approximation is |z| < 3.8). The HDR rows compare
    # cell masses on the coarse hdr_grid of this test, which its resolution limits; they are
    # checked against Monte Carlo in tests/test_queries.cpp.
    for row in q.rows:
        if row.question != "hdr":
            assert abs(row.z) < 4.0, row
        assert row.z == (row.fourier - row.monte_carlo) / row.standard_error


def test_to_pandas(result):
    frame = result.queries.to_pandas()
    assert list(frame.columns) == ["question", "eps", "delta", "probability", "value", "fourier",
                                   "monte_carlo", "standard_error", "z"]
    assert list(frame["question"]) == ["disc"] * 2 + ["joint"] * 2 + ["radius"] * 2 + ["hdr"] * 2
    disc = frame[frame.question == "disc"]
    assert list(disc["value"]) == [d.probability for d in result.queries.disc]
    assert list(disc["monte_carlo"]) == [e["value"] for e in result.queries.monte_carlo.disc]
    assert np.all(frame["standard_error"] > 0)


def test_no_queries_and_no_estimate():
    run = small_run()
    run.queries = None
    r = kc.execute(run)
    assert r.queries is None and r.error_estimate is None and "queries" not in r.report()


def test_error_estimate_under_error_control():
    run = small_run()
    run.queries = None
    run.methods = kc.Methods(fourier=True)
    run.fourier = kc.Fourier(tolerance=1e-2)
    run.grids = kc.Grids(cartesian=kc.Cartesian(x=[-0.5, 1.5], y=[0.5, 2.5], count=24))
    r = kc.execute(run)
    estimate = r.error_estimate
    assert estimate == r.report()["fourier_error_estimate"]
    assert estimate["tolerance"] == 1e-2 and estimate["l1"] <= 1e-2
    assert r.density("fourier", "cartesian").parameters["error_estimate"]["l1"] == estimate["l1"]


def test_densities_have_axes_and_provenance(result):
    d = result.density("fourier", "cartesian")
    assert [a.name for a in d.axes] == ["x", "y"] and d.values.shape == (40, 40)
    assert d.method == "fourier" and "band_limit" in json.dumps(d.parameters)


def png_of(html):
    start = html.index("data:image/png;base64,") + len("data:image/png;base64,")
    return base64.b64decode(html[start:html.index("'", start)])


def test_repr_html(result):
    html = result._repr_html_()
    assert "small-queries" in html and "<table" in html and "monte_carlo" in html
    assert png_of(html).startswith(b"\x89PNG")
    d = result.density("fourier", "orientation")._repr_html_()
    assert "orientation" in d and "theta" in d and png_of(d).startswith(b"\x89PNG")
