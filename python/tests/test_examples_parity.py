"""Acceptance: for every example configuration, the result built in Python from kinerr.config
objects (no YAML text reaches kinerr) equals the CLI's outputs bit for bit: every density
(np.array_equal with the .npy files, sidecars' parameters equal) and the report (equal but for
the wall times).

The examples are reduced the same way on both sides so that the test is fast: Monte Carlo and
brute-force samples, grid counts, band limits, p-nodes and resolution tolerances are capped
(reduce()), tool-frame examples lose their joint queries, and the result is written as YAML for
the CLI. The typed objects are built from the reduced tree with kinerr.config.from_tree. Spatial
arms (`kinerr run`, reduce_spatial(): one example keeps a Gaussian order) and sweeps (`kinerr
sweep`, reduce_sweep()) are compared the same way: every .npy and sidecar of the spatial run and
its report; the sweep's table (.npy), sidecar and CSV columns; and allocations (`kinerr
allocate`, fewer poses and certificate draws, the resolution kept): the whole report.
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


def kind_of(tree):
    chain = tree.get("chain") or {}
    if "allocate" in tree:
        return "allocate"
    if "sweep" in tree:
        return "sweep"
    return "spatial" if any(k in chain for k in ("dh", "poe", "urdf")) else "planar"


def examples_of(directory, kind):
    """The examples the CLI runs as `kind`: planar (`kinerr run`), spatial (`kinerr run`, chain
    with dh, poe or urdf), sweep (`kinerr sweep`) or allocate (`kinerr allocate`)."""
    return [p.name for p in sorted(directory.glob("*.yaml"))
            if kind_of(yaml.safe_load(p.read_text())) == kind]


SOURCE = __import__("pathlib").Path(__import__("os").environ.get("KINERR_SOURCE_DIR", "."))
EXAMPLES = examples_of(SOURCE / "examples", "planar")
SPATIAL_EXAMPLES = examples_of(SOURCE / "examples", "spatial")
SWEEP_EXAMPLES = examples_of(SOURCE / "examples", "sweep")
# `kinerr allocate` examples: kinerr.allocate against the CLI on fewer poses and certificate draws.
ALLOCATE_EXAMPLES = examples_of(SOURCE / "examples", "allocate")
MAX_SO3_BAND_LIMIT = 16
# The spatial example whose (first) Gaussian order is compared; it must have one.
GAUSSIAN_EXAMPLE = "ur5-large.yaml"
MAX_SWEEP_COUNT = 3


def run_cli(cli, command, tree, config_path):
    """`kinerr COMMAND` on `tree` written as YAML to config_path; returns the output directory."""
    config_path.write_text(yaml.safe_dump(tree, sort_keys=False))
    out = config_path.parent / "out"
    subprocess.run([cli, command, str(config_path), "--out", str(out)],
                   check=True, capture_output=True, text=True)
    return out


def reduce_sweep_poses(sweep, source_dir):
    """At most MAX_SWEEP_COUNT angles per joint (or listed poses); a CSV file made absolute."""
    if "grid" in sweep:
        sweep["grid"] = [[a, b if min(n, MAX_SWEEP_COUNT) > 1 else a, min(n, MAX_SWEEP_COUNT)]
                         for a, b, n in sweep["grid"]]
    if "list" in sweep:
        sweep["list"] = sweep["list"][:MAX_SWEEP_COUNT]
    if "csv" in sweep:
        sweep["csv"] = str(source_dir / "examples" / sweep["csv"])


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
    """Every example is planar, spatial, a sweep or an allocation, and each kind is compared
    below."""
    assert len(EXAMPLES) >= 9 and len(SPATIAL_EXAMPLES) >= 4 and len(SWEEP_EXAMPLES) >= 1
    assert len(ALLOCATE_EXAMPLES) >= 2
    every = sorted(p.name for p in (source_dir / "examples").glob("*.yaml"))
    gaussian = yaml.safe_load((source_dir / "examples" / GAUSSIAN_EXAMPLE).read_text())
    assert GAUSSIAN_EXAMPLE in SPATIAL_EXAMPLES and gaussian["methods"]["gaussian"]
    assert sorted(EXAMPLES + SPATIAL_EXAMPLES + SWEEP_EXAMPLES + ALLOCATE_EXAMPLES) == every
    assert EXAMPLES == examples_of(source_dir / "examples", "planar")


@pytest.mark.parametrize("example", EXAMPLES)
def test_python_objects_equal_cli(example, source_dir, cli, tmp_path):
    tree = reduce(yaml.safe_load((source_dir / "examples" / example).read_text()), source_dir)
    out = run_cli(cli, "run", tree, tmp_path / example)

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


def reduce_spatial(tree, source_dir, keep_gaussian):
    """A spatial example with capped Monte Carlo samples and SO(3) band limit, the URDF path
    absolute, and its first Gaussian order if `keep_gaussian` (each order costs seconds, its ball
    integrals, whatever the samples: one example compares them), none otherwise."""
    methods = tree["methods"]
    methods["monte_carlo"]["samples"] = min(methods["monte_carlo"]["samples"], MAX_SAMPLES)
    if "gaussian" in methods:
        if keep_gaussian:
            methods["gaussian"] = methods["gaussian"][:1]
        else:
            del methods["gaussian"]
    if "so3_orientation" in methods:
        so3 = methods["so3_orientation"]
        so3["band_limit"] = min(so3["band_limit"], MAX_SO3_BAND_LIMIT)
    if "urdf" in tree["chain"]:
        tree["chain"]["urdf"] = str(source_dir / "examples" / tree["chain"]["urdf"])
    tree["outputs"] = {"npy": True, "png": False, "report": True}
    return tree


@pytest.mark.parametrize("example", SPATIAL_EXAMPLES)
def test_spatial_objects_equal_cli(example, source_dir, cli, tmp_path):
    tree = yaml.safe_load((source_dir / "examples" / example).read_text())
    tree = reduce_spatial(tree, source_dir, keep_gaussian=example == GAUSSIAN_EXAMPLE)
    out = run_cli(cli, "run", tree, tmp_path / example)

    run = kc.from_tree(tree)
    assert isinstance(run, kc.SpatialRun)
    result = kc.execute(run)
    name = tree.get("name", "run")
    for stem, density in result.densities.items():
        expected = np.load(out / f"{name}-{stem}.npy")
        assert np.array_equal(np.asarray(density.values).reshape(expected.shape), expected), stem
        sidecar = json.loads((out / f"{name}-{stem}.json").read_text())
        assert result.sidecars[stem] == sidecar, stem
        assert density.parameters == sidecar["parameters"], stem
    # The 3-D tool-point grid and its standard errors are files only (no 3-D Cartesian
    # GridDensity kind); its projections are among the densities.
    grid = {f"{name}-position-grid.npy", f"{name}-position-grid-se.npy"}
    stems = {f"{name}-{s}.npy" for s in result.densities}
    assert {p.name for p in out.glob("*.npy")} == stems | grid
    report, cli_report = result.report(), json.loads((out / f"{name}-report.json").read_text())
    assert ("gaussian" in report) == (example == GAUSSIAN_EXAMPLE)
    report.pop("seconds"), cli_report.pop("seconds")
    assert report == cli_report


def reduce_sweep(tree, source_dir):
    """A sweep example with at most MAX_SWEEP_COUNT angles per joint and capped p-nodes."""
    tree = reduce(tree, source_dir)
    reduce_sweep_poses(tree["sweep"], source_dir)
    return tree


@pytest.mark.parametrize("example", SWEEP_EXAMPLES)
def test_sweep_objects_equal_cli(example, source_dir, cli, tmp_path):
    tree = reduce_sweep(yaml.safe_load((source_dir / "examples" / example).read_text()),
                        source_dir)
    out = run_cli(cli, "sweep", tree, tmp_path / example)

    run = kc.from_tree(tree)
    assert isinstance(run, kc.Run) and isinstance(run.sweep, kc.Sweep)
    result = kinerr.sweep(run)
    name = tree.get("name", "run")
    expected = np.load(out / f"{name}-sweep.npy")
    assert result.values.shape == expected.shape and len(result) > 1
    assert np.array_equal(result.values, expected)
    assert result.sidecar() == json.loads((out / f"{name}-sweep.json").read_text())
    table = result.to_pandas()
    assert list(table.columns) == (out / f"{name}-sweep.csv").read_text().splitlines()[0].split(",")


def strip_seconds(value):
    """A report without its wall times, at any depth."""
    if isinstance(value, dict):
        return {k: strip_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [strip_seconds(v) for v in value]
    return value


def typed_allocation(tree):
    """The allocation example's tree as kinerr.allocate objects, key by key (no YAML)."""
    from kinerr.allocate import (Allocate, AllocateConfig, Certificate, Cost, Requirement, Sweep,
                                 Variable)
    run_tree = {k: v for k, v in tree.items() if k not in ("sweep", "allocate")}
    # An allocation file may leave out `grids` (the reader then uses one orientation grid of 8
    # cells, src/app/allocate_config.cpp); kinerr.config.Run always names its grids.
    run_tree.setdefault("grids", {"orientation": {"count": 8}})
    run = kc.from_tree(run_tree)
    a = tree["allocate"]
    variables = [Variable(**{k: Cost(**v) if k == "cost" else v for k, v in var.items()})
                 for var in a["variables"]]
    section = {"requirement": Requirement(**a["requirement"]), "variables": variables}
    if "margin" in a:
        section["margin"] = a["margin"]
    if "certificate" in a:
        section["certificate"] = Certificate(**a["certificate"])
    sweep = Sweep(**tree["sweep"]) if "sweep" in tree else None
    return AllocateConfig(run=run, sweep=sweep, allocate=Allocate(**section))


@pytest.mark.parametrize("example", ALLOCATE_EXAMPLES)
def test_allocate_objects_equal_cli(example, source_dir, cli, tmp_path):
    """The allocation examples with at most MAX_SWEEP_COUNT angles per joint and a smaller
    certificate (the resolution is kept: it is what the allocation was set up for)."""
    tree = yaml.safe_load((source_dir / "examples" / example).read_text())
    reduce_sweep_poses(tree.get("sweep", {}), source_dir)
    certificate = tree["allocate"].setdefault("certificate", {})
    certificate["samples"] = min(certificate.get("samples", MAX_SAMPLES), MAX_SAMPLES)
    out = run_cli(cli, "allocate", tree, tmp_path / example)

    report = kinerr.allocate(typed_allocation(tree))
    name = tree.get("name", "run")
    expected = json.loads((out / f"{name}-allocation.json").read_text())
    assert strip_seconds(report) == strip_seconds(expected)
