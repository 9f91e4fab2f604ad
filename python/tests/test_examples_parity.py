"""Acceptance: for every example configuration, the result built in Python from kinerr.config
objects (no YAML text reaches kinerr) equals the CLI's outputs bit for bit: every density
(np.array_equal with the .npy files, sidecars' parameters equal) and the report (equal but for
the wall times).

The examples are reduced the same way on both sides so that the test is fast: Monte Carlo and
brute-force samples, grid counts, band limits, p-nodes and resolution tolerances are capped
(reduce()), tool-frame examples lose their joint queries, and the result is written as YAML for
the CLI. The typed objects are built from the reduced tree with kinerr.config.from_tree.
"""

import json
import subprocess

import numpy as np
import pytest
import yaml

import kinerr
from kinerr import config as kc

MAX_SAMPLES = 20000
MAX_JOINT_SAMPLES = 6
MAX_COUNT = 40
MAX_BAND_LIMIT = 60
MAX_NODES = 400


def reduce(tree, source_dir):
    """The example with capped samples and counts, data files made absolute."""
    methods = tree.get("methods", {})
    if "monte_carlo" in methods:
        methods["monte_carlo"]["samples"] = min(methods["monte_carlo"]["samples"], MAX_SAMPLES)
    if "brute_force" in methods:
        bf = methods["brute_force"]
        bf["samples_per_joint"] = min(bf["samples_per_joint"], MAX_JOINT_SAMPLES)
    for grid in tree["grids"].values():
        for key in ("count", "x_count", "y_count", "r_count", "phi_count", "theta_count"):
            if key in grid:
                grid[key] = min(grid[key], MAX_COUNT)
    fourier = tree.get("fourier", {})
    if "band_limit" in fourier:
        fourier["band_limit"] = min(fourier["band_limit"], MAX_BAND_LIMIT)
    if "resolution" in fourier:  # the chosen band limit and p-grid grow as the tolerance falls
        fourier["resolution"]["tolerance"] = max(fourier["resolution"]["tolerance"], 1e-3)
    grid = fourier.get("p_grid", {})
    if grid.get("rule") == "gauss_legendre":
        grid["panels"] = max(1, min(grid["panels"], MAX_NODES // grid.get("order", 10)))
    if "queries" in tree:
        tree["queries"]["hdr_grid"] = min(tree["queries"].get("hdr_grid", 201), 61)
        if fourier.get("frame") == "tool":
            # Joint queries in the tool frame sum thousands of frequencies for these tiny
            # half-widths (tens of seconds); the base-frame examples keep theirs.
            tree["queries"].pop("delta", None)
    for link in tree["chain"]["links"]:
        frame = link.get("end_frame_error", {})
        if "file" in frame:
            frame["file"] = str(source_dir / "examples" / frame["file"])
    tree["outputs"] = {"npy": True, "png": False, "report": True}
    return tree


def planar_run_examples(directory):
    """The examples `kinerr run` reads as planar configurations: spatial arms (chain.dh, .poe,
    .urdf), sweeps and allocations (kinerr.allocate) are read by readers of their own."""
    names = []
    for path in sorted(directory.glob("*.yaml")):
        tree = yaml.safe_load(path.read_text())
        chain = tree.get("chain") or {}
        if "sweep" in tree or "allocate" in tree or any(k in chain for k in ("dh", "poe", "urdf")):
            continue
        names.append(path.name)
    return names


EXAMPLES = planar_run_examples(__import__("pathlib").Path(
    __import__("os").environ.get("KINERR_SOURCE_DIR", ".")).joinpath("examples"))


def strip_times(report):
    report = dict(report)
    report.pop("seconds")
    if "queries" in report:
        q = dict(report["queries"])
        q.pop("seconds", None)
        if "monte_carlo" in q:
            q["monte_carlo"] = {k: v for k, v in q["monte_carlo"].items() if k != "seconds"}
        report["queries"] = q
    return report


def test_every_example_is_covered(source_dir):
    assert len(EXAMPLES) >= 9
    assert EXAMPLES == planar_run_examples(source_dir / "examples")


@pytest.mark.parametrize("example", EXAMPLES)
def test_python_objects_equal_cli(example, source_dir, cli, tmp_path):
    tree = reduce(yaml.safe_load((source_dir / "examples" / example).read_text()), source_dir)
    config_path = tmp_path / example
    config_path.write_text(yaml.safe_dump(tree, sort_keys=False))
    out = tmp_path / "out"
    subprocess.run([cli, "run", str(config_path), "--out", str(out)],
                   check=True, capture_output=True, text=True)

    run = kc.from_tree(tree)
    assert isinstance(run, kc.Run)
    result = kc.execute(run)
    name = tree.get("name", "run")
    compared = 0
    for method, grids in result.densities.items():
        for grid, density in grids.items():
            stem = out / f"{name}-{method}-{grid}"
            expected = np.load(f"{stem}.npy")
            assert np.array_equal(density.values, expected), (method, grid)
            sidecar = json.loads(stem.with_suffix(".json").read_text())
            assert sidecar["parameters"] == density.parameters, (method, grid)
            compared += 1
    assert compared == len(list(out.glob("*.npy")))
    cli_report = json.loads((out / f"{name}-report.json").read_text())
    assert strip_times(result.report()) == strip_times(cli_report)
