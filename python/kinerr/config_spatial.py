"""Spatial-arm (SE(3)) and sweep configurations as typed objects (docs/config.md, "Spatial arms"
and "sweep"); re-exported by :mod:`kinerr.config`, whose rules they follow: keyword arguments are
the file's keys, wrong names, types and non-finite numbers raise :class:`kinerr.ConfigError`
naming the field, and everything else is checked by the C++ reader of files
(parse_spatial_config, parse_sweep_config) with its messages::

    from kinerr import config as kc
    arm = kc.SpatialRun(
        units=kc.Units(length="m", angle="deg"),
        chain=kc.DHChain(dh=[kc.DHRow(a=0.4, alpha=0, d=0, theta=0,
                                      joint_error=kc.WrappedNormal(stddev=0.5))] * 3,
                         q=[10, 20, 30]),
        methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo(samples=20000)),
        queries=[kc.SpatialQuery(eps=0.01)])
    result = kc.execute(arm)  # a kinerr.spatial.SpatialResult
"""

from __future__ import annotations

from typing import Any

from . import _core
from .config import SPECS as _PLANAR_SPECS
from .config import (B, Choice, I, JointError, Key, Kind, ListOf, N, Nested, NormalLength, Outputs,
                     Spec, Text, UniformLength, Units, _describe, _spec, config_error)

__all__ = [
    "MappingOf", "SpatialPose", "SpatialLinkError", "DHRow", "DHChain", "PoE", "PoEChain",
    "URDFChain", "Qmc", "SpatialMonteCarlo", "SO3Orientation", "SpatialMethods", "SpatialQuery",
    "AngleDensity", "PositionDensity", "SpatialRun", "SPATIAL_SPECS", "SweepPicture", "Sweep", "SWEEP_SPECS",
    "SCHEMA", "build_from_tree",
]


class MappingOf(Kind):
    """{name: value} with string names (URDF joints)."""

    def __init__(self, item: Kind):
        self.item = item
        self.text = f"mapping of names to {item.text}"

    def check(self, value, field):
        if not isinstance(value, dict):
            raise config_error(field, f"must be a mapping {{name: value}}, got {_describe(value)}")
        out = {}
        for name, v in value.items():
            if not isinstance(name, str):
                raise config_error(field, f"names must be strings, got {_describe(name)}")
            out[name] = self.item.check(v, f"{field}.{name}")
        return out


_numbers = ListOf(N())
_errors = Nested(JointError, NormalLength, UniformLength)

SpatialPose = _spec("SpatialPose", "chain.base / chain.tool / poe.home: {xyz (length unit), rpy "
                    "(angle unit; R = Rz(yaw) Ry(pitch) Rx(roll))}.",
                    [Key("xyz", _numbers), Key("rpy", _numbers)])
SpatialLinkError = _spec("SpatialLinkError", "link_error: 6-D normal right perturbation of the "
                         "link's end frame, exponential coordinates (rho, phi).",
                         [Key("mean", _numbers), Key("covariance", ListOf(_numbers), required=True)])
DHRow = _spec("DHRow", "chain.dh[i]: one DH row (a, d in the length unit, alpha, theta in the "
              "angle unit), its joint type, name, joint error and link error.", [
    Key("a", N(), required=True), Key("alpha", N(), required=True), Key("d", N(), required=True),
    Key("theta", N(), required=True), Key("type", Choice("revolute", "prismatic"), "revolute"),
    Key("name", Text()), Key("joint_error", _errors), Key("link_error", Nested(SpatialLinkError))])
_ends = [Key("base", Nested(SpatialPose)), Key("tool", Nested(SpatialPose))]
DHChain = _spec("DHChain", "chain with a DH table (dh) in the standard or modified convention.", [
    Key("dh", ListOf(Nested(DHRow)), required=True),
    Key("convention", Choice("standard", "modified"), "standard"), Key("q", _numbers)] + _ends)
PoE = _spec("PoE", "chain.poe: space-frame unit screws (rho, phi), home pose, one error per joint.", [
    Key("screws", ListOf(_numbers), required=True), Key("home", Nested(SpatialPose)),
    Key("joint_errors", ListOf(_errors))])
PoEChain = _spec("PoEChain", "chain as a product of exponentials (poe).",
                 [Key("poe", Nested(PoE), required=True), Key("q", _numbers)] + _ends)
URDFChain = _spec("URDFChain", "chain from a URDF file: the joints from base_link to tip_link; q "
                  "and joint_errors by joint name.", [
    Key("urdf", Text(), required=True), Key("base_link", Text(), required=True),
    Key("tip_link", Text(), required=True), Key("q", MappingOf(N())),
    Key("joint_errors", MappingOf(_errors))] + _ends)
Qmc = _spec("Qmc", "methods.monte_carlo.qmc: scrambled Sobol' points in `replicates` replicates.",
            [Key("replicates", I(), 16)])
SpatialMonteCarlo = _spec("SpatialMonteCarlo", "methods.monte_carlo of a spatial run.", [
    Key("samples", I(), 1_000_000), Key("seed", I(), 1), Key("qmc", Nested(Qmc))])
SO3Orientation = _spec("SO3Orientation", "methods.so3_orientation: the exact SO(3) law of the "
                       "orientation at band limit L (axis_map: also its rotation-axis "
                       "distribution).", [Key("band_limit", I(), required=True),
                                          Key("axis_map", B(), False)])
SpatialMethods = _spec("SpatialMethods", "methods of a spatial run (monte_carlo required).", [
    Key("monte_carlo", Nested(SpatialMonteCarlo), required=True),
    Key("gaussian", ListOf(Choice("first", "second", "fourth"))),
    Key("so3_orientation", Nested(SO3Orientation))])
SpatialQuery = _spec("SpatialQuery", "queries[i]: P(|x - x0| < eps) (length unit), jointly with "
                     "rotation-angle error < delta (angle unit) if given; x0 = centre if given.",
                     [Key("eps", N(), required=True), Key("delta", N()), Key("centre", _numbers)])
AngleDensity = _spec("AngleDensity", "angle_density: bins on [0, max] (angle unit).",
                     [Key("bins", I(), 90), Key("max", N())])
PositionDensity = _spec("PositionDensity", "position_density: the tool-point grid (cells per axis, "
                        "half_width per axis in the length unit), the probabilities of its radii "
                        "and highest-density regions.",
                        [Key("cells", ListOf(I())), Key("half_width", _numbers),
                         Key("radii", _numbers), Key("regions", _numbers)])


class SpatialRun(Spec):
    """A spatial configuration (a file whose chain has dh, poe or urdf)."""

    _keys = (
        Key("name", Text(), "run"), Key("units", Nested(Units), required=True),
        Key("chain", Nested(DHChain, PoEChain, URDFChain), required=True),
        Key("methods", Nested(SpatialMethods), required=True),
        Key("queries", ListOf(Nested(SpatialQuery))), Key("outputs", Nested(Outputs), Outputs),
        Key("threads", I(), 0), Key("angle_density", Nested(AngleDensity)),
        Key("position_density", Nested(PositionDensity)))

    def to_spatial_config(self, source: str = "<python>") -> Any:
        """The C++ SpatialRunConfig, read by the file reader's code and rules; `source` names
        the configuration in messages and relative URDF paths are read next to it."""
        return _core._spatial_config_from_tree(self.to_tree(), source)


SweepPicture = _spec("SweepPicture", "sweep.picture: colour by P(|x - x0| < eps) (eps one of "
                     "queries.eps) or by the radius holding probability `radius` (one of "
                     "queries.radii); one of them.", [Key("eps", N()), Key("radius", N())])
Sweep = _spec("Sweep", "sweep: the poses (exactly one of grid, list, csv; angle unit) and the "
              "picture.", [
    Key("grid", ListOf(_numbers)), Key("list", ListOf(_numbers)), Key("csv", Text()),
    Key("picture", Nested(SweepPicture))])

# Every mapping of the spatial and sweep schemas by YAML path ("[]": list items, "{}": values of
# a name mapping); the parity test walks them as it walks kinerr.config.SPECS.
SPATIAL_SPECS: dict[str, tuple[type, ...]] = {
    "": (SpatialRun,), "units": (Units,), "chain": (DHChain, PoEChain, URDFChain),
    "chain.dh[]": (DHRow,), "chain.dh[].link_error": (SpatialLinkError,), "chain.poe": (PoE,),
    "chain.poe.home": (SpatialPose,), "chain.base": (SpatialPose,), "chain.tool": (SpatialPose,),
    "methods": (SpatialMethods,), "methods.monte_carlo": (SpatialMonteCarlo,),
    "methods.monte_carlo.qmc": (Qmc,), "methods.so3_orientation": (SO3Orientation,),
    "queries[]": (SpatialQuery,), "angle_density": (AngleDensity,), "outputs": (Outputs,),
    "position_density": (PositionDensity,),
}
# A joint's error: the planar angle families (revolute) or a length family (prismatic).
for _path in ("chain.dh[].joint_error", "chain.poe.joint_errors[]", "chain.joint_errors{}"):
    SPATIAL_SPECS[_path] = _PLANAR_SPECS["chain.links[].joint_error"] + (NormalLength, UniformLength)
SWEEP_SPECS: dict[str, tuple[type, ...]] = {"sweep": (Sweep,), "sweep.picture": (SweepPicture,)}
# The schema by section of docs/config.md: "planar" (the text before the first "## " heading),
# then each "## " section by the first `name` of its heading, or its first word in lower case. A
# new section needs its entry here, or its objects' NAME_SPECS in kinerr.config (the parity
# test fails without one).
SCHEMA: dict[str, dict[str, tuple[type, ...]]] = {
    "planar": _PLANAR_SPECS, "sweep": SWEEP_SPECS, "spatial": SPATIAL_SPECS}


def _concrete(classes: tuple) -> list:
    out = []
    for cls in classes:
        subclasses = cls.__subclasses__()
        out += _concrete(tuple(subclasses)) if subclasses else [cls]
    return out


def _choose(classes: list, tree: dict, field: str) -> type:
    """The class whose fixed keys (family, rule) match the tree and whose keys hold its names."""
    fitting = [c for c in classes if all(tree.get(k) == v for k, v in c._fixed.items())
               and set(tree) <= {k.name for k in c._keys} | set(c._fixed)]
    if not fitting:  # let the closest class name the bad key
        fitting = [c for c in classes if all(tree.get(k) == v for k, v in c._fixed.items())] or classes
    return fitting[0]


def _build(kind: Kind, value: Any, field: str) -> Any:
    from .config import Component, Mixture  # noqa: F401  (mixture components are flattened)

    if isinstance(kind, Nested) and isinstance(value, dict):
        return build_from_tree(value, _concrete(kind.classes), field)
    if isinstance(kind, ListOf) and isinstance(value, list):
        return [_build(kind.item, v, f"{field}[{i}]") for i, v in enumerate(value)]
    if isinstance(kind, MappingOf) and isinstance(value, dict):
        return {k: _build(kind.item, v, f"{field}.{k}") for k, v in value.items()}
    return value


def build_from_tree(tree: dict, classes: Any, field: str = "") -> Spec:
    """The typed objects of a mapping (what a YAML file holds) for one of `classes`, chosen by
    the mapping's fixed keys (family, rule) and names; nested mappings by their keys' kinds."""
    from .config import Component

    if not isinstance(classes, (list, tuple)):
        classes = [classes]
    if not isinstance(tree, dict):
        raise config_error(field or "(top level)", f"must be a mapping, got {_describe(tree)}")
    cls = _choose(list(classes), tree, field)
    keys = {k.name: k for k in cls._keys}
    kwargs = {}
    for name, value in tree.items():
        if name in cls._fixed:
            continue
        child = f"{field}.{name}" if field else name
        if name == "components" and isinstance(value, list):  # mixture: weight + a family
            value = [Component(weight=v.get("weight"), error=build_from_tree(
                {k: x for k, x in v.items() if k != "weight"}, _concrete((JointError,)), child))
                for v in value]
        elif name in keys:
            value = _build(keys[name].kind, value, child)
        kwargs[name] = value
    return cls(**kwargs)
