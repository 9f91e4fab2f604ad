"""Tolerance allocation from Python: kinerr.allocate(AllocateConfig(...)).

The typed objects spell the `allocate` section of docs/config.md key by key (and the `sweep`
section that gives the poses); kinerr.allocate() sends the whole configuration through the same
reader and rules as `kinerr allocate` (docs/allocation.md) and returns its report, the dict that
NAME-allocation.json holds. Bad values raise kinerr.ConfigError with the file's messages.

    from kinerr import config as kc
    from kinerr.allocate import AllocateConfig, Allocate, Requirement, Variable, Cost
    cfg = AllocateConfig(run=kc.Run(...), allocate=Allocate(
        requirement=Requirement(eps=0.5, probability=0.99),
        variables=[Variable(joint=1, bounds=[1, 20], cost=Cost(coefficient=2, exponent=1))]))
    report = kinerr.allocate(cfg)
    report["allocation"]["spreads"], report["certificate"]["holds"]
"""

from __future__ import annotations

import json
import os
from typing import Any

from . import _core
from . import config as _config
from .config import (Integer, Interval, Key, ListOf, Nested, Number, Run, Spec, Text, _describe,
                     _spec, config_error)

__all__ = ["AllocateConfig", "Allocate", "Requirement", "Variable", "Cost", "Certificate",
           "Sweep", "SPECS", "allocate"]

N, I = Number, Integer

Requirement = _spec("Requirement", "allocate.requirement: P(|x - x0| < eps [, |theta - theta0| < "
                    "delta]) >= probability (eps: length unit, delta: angle unit).", [
                        Key("eps", N(), required=True), Key("probability", N(), required=True),
                        Key("delta", N())])
Cost = _spec("Cost", "allocate.variables[i].cost: coefficient / spread^exponent.", [
    Key("coefficient", N(), 1.0), Key("exponent", N(), 1.0)])
Variable = _spec("Variable", "allocate.variables[i]: one joint's or link's spread (1-based), with "
                 "bounds and a cost, or grades [[spread, price], ...].", [
                     Key("joint", I()), Key("link", I()), Key("bounds", Interval()),
                     Key("cost", Nested(Cost)), Key("grades", ListOf(Interval()))])
Certificate = _spec("Certificate", "allocate.certificate: Monte Carlo draws per binding pose and "
                    "the seed.", [Key("samples", I(), 400000), Key("seed", I(), 1)])
Allocate = _spec("Allocate", "allocate: the requirement, the design margin, the variables and "
                 "the certificate.", [
                     Key("requirement", Nested(Requirement), required=True),
                     Key("margin", N(), 0.0005),
                     Key("variables", ListOf(Nested(Variable)), required=True),
                     Key("certificate", Nested(Certificate), Certificate)])
Sweep = _spec("Sweep", "sweep: the poses (one of grid [[from, to, count], ...], list of joint "
              "vectors, csv file name; angle unit).", [
                  Key("grid", ListOf(ListOf(N()))), Key("list", ListOf(ListOf(N()))),
                  Key("csv", Text())])


class AllocateConfig(Spec):
    """A whole allocation configuration: a planar run (kinerr.config.Run, without queries), an
    optional sweep for the poses, and the allocate section."""

    _keys = (Key("run", Nested(Run), required=True), Key("sweep", Nested(Sweep)),
             Key("allocate", Nested(Allocate), required=True))

    def to_tree(self) -> dict:
        tree = self.run.to_tree()
        if self.sweep is not None:
            tree["sweep"] = self.sweep.to_tree()
        tree["allocate"] = self.allocate.to_tree()
        return tree


# Every mapping of the allocate schema by its YAML path (as kinerr.config.SPECS), registered as
# kinerr.config.ALLOCATE_SPECS: the parity test's convention for a config.md section's objects.
SPECS: dict[str, tuple[type, ...]] = {
    "allocate": (Allocate,), "allocate.requirement": (Requirement,),
    "allocate.variables[]": (Variable,), "allocate.variables[].cost": (Cost,),
    "allocate.certificate": (Certificate,), "sweep": (Sweep,),
}
_config.ALLOCATE_SPECS = SPECS


def allocate(config: AllocateConfig, out: str | os.PathLike | None = None,
             source: str = "<python>", directory: str | os.PathLike = ".") -> dict[str, Any]:
    """Runs `kinerr allocate` on `config` and returns the report (NAME-allocation.json's dict).

    With `out`, the output set (report, CSV, manifest) is written there too. `directory` is where
    a relative sweep.csv is read. A certificate that fails is report["certificate"]["holds"]
    False (the CLI's exit 3). Raises kinerr.ConfigError / kinerr.InvalidInput as the CLI refuses.
    """
    if not isinstance(config, AllocateConfig):
        raise config_error("config", f"must be a kinerr.allocate.AllocateConfig, got "
                           f"{_describe(config)}")
    text = json.dumps(config.to_tree())  # JSON is YAML: the reader sees what a file would hold
    return _core._allocate_text(text, source, os.fspath(directory),
                                None if out is None else os.fspath(out))
