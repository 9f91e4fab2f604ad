"""Configurations and runs through the bindings: what `kinerr run` does, from Python."""

import json

import numpy as np
import pytest

import kinerr

CONFIG = """\
name: three-link
units: {length: cm, angle: deg}
chain:
  links:
    - {length: 100, nominal_angle: 20, joint_error: {family: wrapped_normal, stddev: 25}}
    - {length: 80, nominal_angle: 40, joint_error: {family: wrapped_normal, stddev: 35}}
    - {length: 60, nominal_angle: -30, joint_error: {family: wrapped_normal, stddev: 30}}
fourier:
  band_limit: 16
  p_grid: {rule: gauss_legendre, p_max: 1.0, panels: 40, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 1000000, seed: 7}
grids:
  cartesian: {x: [-250, 250], y: [-250, 250], count: 48}
  orientation: {count: 36}
outputs: {npy: true, png: true, report: true}
"""


@pytest.fixture(scope="module")
def result():
    return kinerr.execute_run(kinerr.parse_run_config(CONFIG, "three-link.yaml"))


def test_parsed_configuration():
    config = kinerr.parse_run_config(CONFIG, "three-link.yaml")
    assert config.name == "three-link" and config.source == "three-link.yaml"
    assert config.chain.length_unit == "cm" and len(config.chain) == 3
    assert config.chain.links[0].nominal_angle == pytest.approx(np.radians(20))
    assert config.chain.links[1].joint_error.stddev == pytest.approx(np.radians(35))
    assert config.fourier_spec.band_limit == 16
    assert config.fourier_spec.quadrature.rule == "gauss_legendre"
    assert config.brute_force is None and config.polar is None
    assert config.monte_carlo.samples == 1000000 and config.monte_carlo.seed == 7
    assert config.cartesian.x_count == 48
    config.polar = kinerr.PolarGridSpec(r_max=250, r_count=20, phi_count=36)
    config.fourier_spec.band_limit = 12  # non-optional members are references
    assert config.polar.r_count == 20 and config.fourier_spec.band_limit == 12
    grids = kinerr.make_grids(config)
    assert sorted(grids) == ["cartesian", "orientation", "polar"]
    assert grids["polar"].shape == (20, 36)


def test_run_densities(result):
    assert sorted(result.densities) == ["fourier", "monte_carlo"]
    fourier = result.density("fourier", "cartesian")
    assert fourier.values.shape == (48, 48) and fourier.axes[0].unit == "cm"
    assert fourier.parameters["band_limit"] == 16
    assert result.densities["fourier"]["cartesian"].values.base is not None  # a view, no copy
    mc = result.density("monte_carlo", "cartesian")
    # The same arm, grid and budget as tests/cli/test_cli.sh: mass within 0.01, L1 to Monte Carlo
    # within the expected L1 of the sampling noise, sqrt(2/pi) sum_i sqrt(q_i (1 - q_i) / N),
    # plus 0.07 for point values against cell averages on 10.4 cm cells (measured 0.055 there).
    assert kinerr.total_mass(fourier) == pytest.approx(1.0, abs=0.01)
    q = mc.values * mc.cell_measures()
    noise = np.sqrt(2 / np.pi) * np.sqrt(q * (1 - q) / 1_000_000).sum()
    assert kinerr.l1_distance(fourier, mc) < noise + 0.07
    report = kinerr.compare_methods(result)
    assert report["cartesian"]["methods"]["fourier"]["total_mass"] == kinerr.total_mass(fourier)
    assert report["cartesian"]["distances"][0]["l1"] == kinerr.l1_distance(fourier, mc)
    assert "grid cartesian" in kinerr.format_summary(result)
    assert set(result.seconds) == {"fourier", "monte_carlo"}
    with pytest.raises(KeyError):
        result.density("brute_force", "cartesian")


def test_write_run_outputs(result, tmp_path):
    files = kinerr.write_run_outputs(result, tmp_path)
    stored = np.load(tmp_path / "three-link-fourier-cartesian.npy")
    np.testing.assert_array_equal(stored, result.density("fourier", "cartesian").values)
    sidecar = json.loads((tmp_path / "three-link-fourier-cartesian.json").read_text())
    assert [a["name"] for a in sidecar["axes"]] == ["x", "y"]
    assert (tmp_path / "three-link-position.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads((tmp_path / "three-link-report.json").read_text())["run"] == "three-link"
    # The manifest, written last, marks the set whole; an altered file makes it unfinished.
    assert kinerr.find_output_sets(tmp_path) == ["three-link"]
    check = kinerr.check_output_set(tmp_path, "three-link")
    assert check["complete"], check["problem"]
    assert sorted(f["name"] for f in check["files"]) == sorted(files[:-1])
    assert files[-1] == "three-link-manifest.json"
    with open(tmp_path / "three-link-report.json", "a") as report:
        report.write(" ")
    assert not kinerr.check_output_set(tmp_path, "three-link")["complete"]
    with pytest.raises(kinerr.OutputError):
        kinerr.write_run_outputs(result, tmp_path / "three-link-report.json")


def test_paper_run_config_and_files(source_dir):
    paper = kinerr.paper_run_config(0.1)
    assert paper.fourier_spec.band_limit == 10 and len(paper.fourier_spec.quadrature) == 300
    assert paper.brute_force.samples_per_factor == 60 and paper.monte_carlo.samples == 10_000_000
    example = kinerr.load_run_config(source_dir / "examples" / "paper-figure2.yaml")
    assert example.chain.describe() == paper.chain.describe()
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr.load_run_config(source_dir / "no-such-file.yaml")
    assert str(raised.value).endswith("no-such-file.yaml: cannot read the file")


def test_config_errors_name_the_field():
    cases = {
        "units: {length: m, angle: deg}\nchain: {links: []}\ngrids: {orientation: {count: 8}}\n": "chain.links",
        CONFIG.replace("stddev: 25}", "stddev: -25}"): "chain.links[0].joint_error.stddev",
        CONFIG.replace("band_limit: 16", "band_limit: 1000"): "fourier.band_limit",
    }
    for text, field in cases.items():
        with pytest.raises(kinerr.ConfigError) as raised:
            kinerr.parse_run_config(text, "arm.yaml")
        assert str(raised.value).startswith(f"arm.yaml: {field}"), str(raised.value)


def test_newer_configuration_keys():
    text = CONFIG.replace("  band_limit: 16\n  p_grid: {rule: gauss_legendre, p_max: 1.0, panels: 40, order: 10}\n",
                          "  resolution: {tolerance: 0.001}\n")
    text = text.replace("  fourier: true\n", "  fourier: true\n  gaussian_first_order: true\n")
    text += "threads: 2\n"
    config = kinerr.parse_run_config(text, "arm.yaml")
    assert config.fourier_spec.resolution_tolerance == 0.001
    assert config.gaussian_first_order and not config.gaussian_second_order
    assert config.threads == 2
    assert kinerr.parse_run_config(CONFIG).fourier_spec.resolution_tolerance is None
    spec = kinerr.FourierSpec(resolution_tolerance=0.01)
    assert spec.resolution_tolerance == 0.01 and spec.band_limit == 10


def test_findings_name_an_unresolved_band_limit():
    """A band limit of 1 for a joint with a 30 degree spread leaves e^{2i theta} (|c_2| = 0.58) out:
    the run says so in result.findings (what the CLI prints as a warning); at band limit 24 the
    dropped harmonics are below 1e-30 and there is no warning."""
    text = """\
name: single-joint
units: {length: m, angle: deg}
chain: {links: [{length: 1, joint_error: {family: wrapped_normal, stddev: 30}}]}
fourier: {band_limit: BAND}
grids: {orientation: {count: 64}}
"""
    coarse = kinerr.execute_run(kinerr.parse_run_config(text.replace("BAND", "1"))).findings
    bands = [f for f in coarse if f["check"] == "orientation_band"]
    assert bands and bands[0]["severity"] == "warning"
    assert bands[0]["field"].startswith("fourier.band_limit") and bands[0]["value"] > bands[0]["limit"]
    fine = kinerr.execute_run(kinerr.parse_run_config(text.replace("BAND", "24"))).findings
    assert not [f for f in fine if f["severity"] == "warning"], fine


def test_cross_check(result):
    """Issue 12: the run cross-checks Fourier against its Monte Carlo run; the dict is the report's."""
    cc = result.cross_check
    assert cc is not None and cc["alpha"] == pytest.approx(1e-3)
    l1 = [c for c in cc["checks"] if c["quantity"].startswith("grids.cartesian")]
    assert len(l1) == 1 and l1[0]["reference"] == "monte_carlo"
    for c in cc["checks"]:
        assert c["agrees"] == (c["statistic"] <= c["limit"])
    assert cc["agrees"] == all(c["agrees"] for c in cc["checks"])
    assert result.refused == (not cc["agrees"] and False)  # fourier.unresolved is warn here


def test_cross_check_flags_an_under_resolved_run():
    text = CONFIG.replace("band_limit: 16", "band_limit: 2").replace("samples: 1000000", "samples: 200000")
    r = kinerr.execute_run(kinerr.parse_run_config(text, "coarse.yaml"))
    assert not r.cross_check["agrees"]
    errors = [f for f in r.findings if f["check"] == "cross_check"]
    assert errors and all(f["severity"] == "error" for f in errors)
