"""kinerr.allocate (python/kinerr/allocate.py) against `kinerr allocate` on the same
configuration: the typed objects give the file's tree, the same allocation and certificate as the
CLI's report, the file's refusals with the file's messages, and an output set when asked."""

import json
import pathlib
import subprocess

import pytest

import kinerr
from kinerr import config as kc
from kinerr.allocate import (Allocate, AllocateConfig, Certificate, Cost, Requirement, Sweep,
                             Variable)

# A 2R arm with spreads >= 15 deg: M = 36 and p_max = 25 resolve it (tests/test_allocate.cpp).
YAML = """name: py-alloc
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 20, joint_error: {family: wrapped_normal, stddev: 15}}
    - {length: 0.7, nominal_angle: 70, joint_error: {family: wrapped_normal, stddev: 15}}
fourier:
  band_limit: 36
  p_grid: {rule: gauss_legendre, p_max: 25, panels: 25, order: 10}
methods: {fourier: true}
grids: {orientation: {count: 8}}
sweep: {list: [[20, 70], [20, 100]]}
allocate:
  requirement: {eps: 1.0, probability: 0.95}
  variables:
    - {joint: 1, bounds: [15, 60], cost: {coefficient: 2, exponent: 1}}
    - {joint: 2, bounds: [15, 60]}
  certificate: {samples: 20000, seed: 3}
"""


def typed():
    run = kc.Run(name="py-alloc", units=kc.Units(length="m", angle="deg"),
                 chain=kc.Chain(links=[
                     kc.Link(length=1.0, nominal_angle=20, joint_error=kc.WrappedNormal(stddev=15)),
                     kc.Link(length=0.7, nominal_angle=70, joint_error=kc.WrappedNormal(stddev=15))]),
                 fourier=kc.Fourier(band_limit=36,
                                    p_grid=kc.GaussLegendre(p_max=25, panels=25, order=10)),
                 methods=kc.Methods(fourier=True),
                 grids=kc.Grids(orientation=kc.Orientation(count=8)))
    return AllocateConfig(run=run, sweep=Sweep(list=[[20, 70], [20, 100]]), allocate=Allocate(
        requirement=Requirement(eps=1.0, probability=0.95),
        variables=[Variable(joint=1, bounds=[15, 60], cost=Cost(coefficient=2, exponent=1)),
                   Variable(joint=2, bounds=[15, 60])],
        certificate=Certificate(samples=20000, seed=3)))


def test_typed_config_matches_the_cli(tmp_path, cli):
    path = tmp_path / "a.yaml"
    path.write_text(YAML)
    subprocess.run([cli, "allocate", str(path), "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    expected = json.loads((tmp_path / "cli" / "py-alloc-allocation.json").read_text())
    report = kinerr.allocate(typed(), out=tmp_path / "py")
    for key in ("allocation", "stack_ups", "binding_poses", "design_target", "variables"):
        assert report[key] == expected[key], key
    assert report["certificate"]["poses"] == expected["certificate"]["poses"]
    assert report["certificate"]["holds"]
    assert kinerr.check_output_set(str(tmp_path / "py"), "py-alloc")["complete"]


def test_refusals_carry_the_file_messages():
    cfg = typed()
    cfg.allocate.variables[0].bounds = [60, 15]
    with pytest.raises(kinerr.ConfigError, match=r"allocate.variables\[0\].bounds: need 0 < "
                                                 r"lower < upper"):
        kinerr.allocate(cfg)
    with pytest.raises(kinerr.ConfigError, match="Variable.spread: unknown keyword"):
        Variable(joint=1, spread=3)
    with pytest.raises(kinerr.ConfigError, match="config: must be"):
        kinerr.allocate({"allocate": {}})
