"""Run configurations as typed Python objects: every key of docs/config.md, with its name and default.

Each class below is one mapping of the YAML schema; its keyword arguments are that mapping's keys
(numbers in the units of ``Units``, as in a file). Wrong names, wrong types and non-finite numbers
raise :class:`kinerr.ConfigError` naming the field when the object is built or an attribute set.
:meth:`Run.to_run_config` hands the tree to the C++ configuration reader (the code ``kinerr run``
uses for files, minus the YAML text), so every other rule and message is the file's
(docs/validation.md), without the ``(line N)`` a file would add::

    from kinerr import config as kc
    run = kc.Run(units=kc.Units(length="m", angle="deg"),
                 chain=kc.Chain(links=[kc.Link(length=1.0, nominal_angle=30,
                                               joint_error=kc.WrappedNormal(stddev=5))] * 3),
                 grids=kc.Grids(polar=kc.Polar(r_max=3.2, r_count=100, phi_count=90)))
    result = kc.execute(run)

Only keys that were given (or nested mappings holding given keys) are written into the tree, so
a default is the reader's default and keys that exclude each other are refused as in a file.
Adding a key to the schema means adding one ``Key`` to the class of its mapping (``_keys``).
"""

from __future__ import annotations

import math
import numbers
from typing import Any, ClassVar, Sequence

from . import _core

__all__ = [
    "Key", "Spec", "Units", "Pose", "Target", "Exact", "WrappedNormal", "WrappedNormalPaperEq9",
    "VonMises", "Uniform", "WrappedCauchy", "Component", "Mixture", "Empirical", "NormalLength",
    "UniformLength", "Smoothing", "EndFrameError", "Link", "Chain", "PaperUniform", "Trapezoid",
    "GaussLegendre", "Resolution", "Window", "Fourier", "BruteForce", "MonteCarlo", "Methods",
    "Limits", "Cartesian", "Polar", "Orientation", "Full", "Grids", "Outputs", "Queries", "Run",
    "SPECS", "execute", "from_tree",
]  # + the spatial and sweep objects of kinerr.config_spatial (imported at the end)


def config_error(field: str, problem: str) -> Exception:
    """A kinerr.ConfigError reading 'FIELD: problem' (file '<python>')."""
    error = _core.ConfigError(f"{field}: {problem}")
    error.file = "<python>"
    error.field = field
    return error


# Value kinds: each checks a Python value for one key and returns it in the form the tree holds.
class Kind:
    text = "a value"

    def check(self, value: Any, field: str) -> Any:  # pragma: no cover - overridden
        raise NotImplementedError


def _describe(value: Any) -> str:
    if isinstance(value, str):
        return f"the string {value!r}"
    return f"{type(value).__name__} {value!r}"


class Number(Kind):
    text = "a number"

    def check(self, value, field):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise config_error(field, f"must be a number, got {_describe(value)}")
        if isinstance(value, numbers.Integral):  # kept as written: messages quote it as a file would
            return int(value)
        value = float(value)
        if not math.isfinite(value):
            raise config_error(field, f"must be a finite number, got {value!r}")
        return value


class Integer(Kind):
    text = "an integer"

    def check(self, value, field):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise config_error(field, f"must be an integer, got {_describe(value)}")
        if isinstance(value, numbers.Integral):
            return int(value)
        if not math.isfinite(float(value)):
            raise config_error(field, f"must be a finite number, got {float(value)!r}")
        if float(value) != math.floor(float(value)):  # as in a file: 1e6 is an integer
            raise config_error(field, f"must be an integer, got {value!r}")
        return int(value)


class Bool(Kind):
    text = "True or False"

    def check(self, value, field):
        if not isinstance(value, bool):
            raise config_error(field, f"must be True or False, got {_describe(value)}")
        return value


class Text(Kind):
    text = "a string"

    def check(self, value, field):
        if not isinstance(value, str):
            raise config_error(field, f"must be a string, got {_describe(value)}")
        return value


class Choice(Text):
    def __init__(self, *options: str):
        self.options = options
        self.text = " ".join(options)

    def check(self, value, field):
        value = super().check(value, field)
        if value not in self.options:
            raise config_error(field, f"unknown value {value!r} (expected one of: "
                               f"{', '.join(self.options)})")
        return value


class ListOf(Kind):
    def __init__(self, item: Kind, scalar_ok: bool = False):
        self.item, self.scalar_ok = item, scalar_ok
        self.text = f"list of {item.text}" + (" or one" if scalar_ok else "")

    def check(self, value, field):
        if self.scalar_ok and not isinstance(value, (list, tuple)) and not hasattr(value, "tolist"):
            return self.item.check(value, field)
        if hasattr(value, "tolist"):  # numpy arrays
            value = value.tolist()
        if not isinstance(value, (list, tuple)):
            raise config_error(field, f"must be a list, got {_describe(value)}")
        return [self.item.check(v, f"{field}[{i}]") for i, v in enumerate(value)]


class Interval(ListOf):
    """[lo, hi] (two numbers; the reader checks lo < hi)."""

    def __init__(self):
        super().__init__(Number())
        self.text = "[lo, hi]"

    def check(self, value, field):
        value = super().check(value, field)
        if len(value) != 2:
            raise config_error(field, "must be a list [lo, hi]")
        return value


class Nested(Kind):
    """One of the given Spec classes (or, with `strings`, one of these names)."""

    def __init__(self, *classes: type, strings: Sequence[str] = ()):
        self.classes, self.strings = classes, tuple(strings)
        self.text = " or ".join([c.__name__ for c in classes] + list(self.strings))

    def check(self, value, field):
        if isinstance(value, str) and self.strings:
            return Choice(*self.strings).check(value, field)
        if not isinstance(value, self.classes):
            raise config_error(field, f"must be {self.text}, got {_describe(value)}")
        return value


class Key:
    """One key of a mapping: its name, kind and default (None: absent unless given)."""

    def __init__(self, name: str, kind: Kind, default: Any = None, required: bool = False,
                 doc: str = ""):
        self.name, self.kind, self.default, self.required, self.doc = (
            name, kind, default, required, doc)


def _tree(value: Any) -> Any:
    if isinstance(value, Spec):
        return value.to_tree()
    if isinstance(value, list):
        return [_tree(v) for v in value]
    if isinstance(value, dict):  # {name: value} mappings (URDF joints)
        return {k: _tree(v) for k, v in value.items()}
    return value


class Spec:
    """A mapping of the configuration schema; subclasses list their keys in `_keys`."""

    _keys: ClassVar[tuple[Key, ...]] = ()
    _fixed: ClassVar[dict[str, str]] = {}  # keys written for the class itself (family, rule)

    def __init__(self, **kwargs: Any):
        object.__setattr__(self, "_given", set())
        names = {k.name for k in self._keys}
        for name in kwargs:
            if name not in names:
                raise config_error(f"{type(self).__name__}.{name}", "unknown keyword argument "
                                   f"(allowed: {', '.join(sorted(names)) or 'none'})")
        for key in self._keys:
            if key.name in kwargs and kwargs[key.name] is not None:
                setattr(self, key.name, kwargs[key.name])
            elif key.required:
                raise config_error(f"{type(self).__name__}.{key.name}",
                                   f"missing required keyword argument '{key.name}'")
            else:
                default = key.default() if callable(key.default) else key.default
                object.__setattr__(self, key.name, default)

    def __setattr__(self, name: str, value: Any) -> None:
        key = next((k for k in self._keys if k.name == name), None)
        field = f"{type(self).__name__}.{name}"
        if key is None:
            raise config_error(field, "unknown attribute (allowed: "
                               f"{', '.join(sorted(k.name for k in self._keys))})")
        if value is None:
            if key.required:
                raise config_error(field, "is required")
            self._given.discard(name)
            object.__setattr__(self, name, key.default() if callable(key.default) else key.default)
            return
        object.__setattr__(self, name, key.kind.check(value, field))
        self._given.add(name)

    def to_tree(self) -> dict:
        """The mapping a YAML file would hold: given keys, and nested mappings that hold some."""
        tree: dict = dict(self._fixed)
        for key in self._keys:
            value = getattr(self, key.name)
            if key.name in self._given:
                tree[key.name] = _tree(value)
            elif isinstance(value, Spec) and value.to_tree():
                tree[key.name] = value.to_tree()
        return tree

    def __repr__(self) -> str:
        given = ", ".join(f"{k.name}={getattr(self, k.name)!r}" for k in self._keys
                          if k.name in self._given)
        return f"{type(self).__name__}({given})"

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.to_tree() == other.to_tree()  # type: ignore


def _spec(name: str, doc: str, keys: Sequence[Key], fixed: dict | None = None,
          bases: tuple = (Spec,)) -> type:
    cls = type(name, bases, {"__doc__": doc, "_keys": tuple(keys), "_fixed": fixed or {}})
    cls.__module__ = __name__
    return cls


N, I, B = Number, Integer, Bool

Units = _spec("Units", "units: the length unit of every length and the angle unit of every angle.", [
    Key("length", Choice("m", "mm", "cm", "um", "in", "ft", "unit"), required=True),
    Key("angle", Choice("deg", "rad"), required=True)])
Pose = _spec("Pose", "chain.base / chain.tool: a fixed pose {x, y, theta} (theta in the angle unit).",
             [Key("x", N(), 0.0), Key("y", N(), 0.0), Key("theta", N(), 0.0)])
Target = _spec("Target", "queries.target: x0 and theta0 key by key; absent keys: the nominal tool pose.",
               [Key("x", N()), Key("y", N()), Key("theta", N())])


class JointError(Spec):
    """Base of the joint error families (chain.links[i].joint_error)."""


def _family(name: str, family: str, doc: str, keys: Sequence[Key]) -> type:
    offset = [] if family == "exact" else [Key("offset", N(), doc="shift of the error (angle unit)")]
    return _spec(name, f"joint_error {{family: {family}}}: {doc}", list(keys) + offset,
                 {"family": family}, (JointError,))


Exact = _family("Exact", "exact", "no error.", [])
WrappedNormal = _family("WrappedNormal", "wrapped_normal", "standard deviation (angle unit).",
                        [Key("stddev", N(), required=True)])
WrappedNormalPaperEq9 = _family("WrappedNormalPaperEq9", "wrapped_normal_paper_eq9",
                                "the paper's eq. 9, c_n = exp(-n^2 sigma2), sigma2 in rad^2.",
                                [Key("sigma2", N(), required=True)])
VonMises = _family("VonMises", "von_mises", "kappa (1/rad^2) or stddev (angle unit), one of them.",
                   [Key("kappa", N()), Key("stddev", N())])
Uniform = _family("Uniform", "uniform", "backlash of total width (angle unit).",
                  [Key("width", N(), required=True)])
WrappedCauchy = _family("WrappedCauchy", "wrapped_cauchy", "scale (angle unit) or rho, one of them.",
                        [Key("scale", N()), Key("rho", N())])
Empirical = _family("Empirical", "empirical",
                    "measured angle errors: samples (angle unit) or a CSV file (+ column), bandwidth.",
                    [Key("samples", ListOf(N())), Key("file", Text()), Key("column", Text()),
                     Key("bandwidth", N())])


class Component(Spec):
    """One component of a Mixture: weight and a joint error family (not Exact)."""

    _keys = (Key("weight", N(), required=True), Key("error", Nested(JointError), required=True))

    def to_tree(self) -> dict:
        tree = {"weight": self.weight} if "weight" in self._given else {}
        tree.update(self.error.to_tree())
        return tree


Mixture = _family("Mixture", "mixture", "sum of weight x family; weights sum to 1.",
                  [Key("components", ListOf(Nested(Component)), required=True)])
NormalLength = _spec("NormalLength", "length_error {family: normal, stddev} (length unit).",
                     [Key("stddev", N(), required=True)], {"family": "normal"})
UniformLength = _spec("UniformLength", "length_error {family: uniform, width} (length unit).",
                      [Key("width", N(), required=True)], {"family": "uniform"})
Smoothing = _spec("Smoothing", "end_frame_error.smoothing: position (length), angle (angle unit).",
                  [Key("position", N()), Key("angle", N())])
EndFrameError = _spec("EndFrameError", "chain.links[i].end_frame_error: measured end-frame errors.", [
    Key("samples", ListOf(ListOf(N()))), Key("file", Text()), Key("smoothing", Nested(Smoothing))])
Link = _spec("Link", "chain.links[i]: a link T(L) after a joint R(nominal_angle + error).", [
    Key("length", N(), required=True), Key("nominal_angle", N(), 0.0),
    Key("joint_error", Nested(JointError)), Key("length_error", Nested(NormalLength, UniformLength)),
    Key("end_frame_error", Nested(EndFrameError)), Key("range", Interval())])
Chain = _spec("Chain", "chain: the links (repeated `repeat` times) between base and tool.", [
    Key("links", ListOf(Nested(Link)), required=True), Key("repeat", I(), 1),
    Key("base", Nested(Pose)), Key("tool", Nested(Pose))])
PaperUniform = _spec("PaperUniform", "p_grid {rule: paper_uniform}: p_k = k step, k = 1..count.",
                     [Key("step", N(), required=True), Key("count", I(), required=True)],
                     {"rule": "paper_uniform"})
Trapezoid = _spec("Trapezoid", "p_grid {rule: trapezoid}: k = 0..count with the p = 0 correction.",
                  [Key("step", N(), required=True), Key("count", I(), required=True)],
                  {"rule": "trapezoid"})
GaussLegendre = _spec("GaussLegendre", "p_grid {rule: gauss_legendre} on [0, p_max].", [
    Key("p_max", N(), required=True), Key("panels", I(), required=True), Key("order", I(), 10)],
    {"rule": "gauss_legendre"})
Resolution = _spec("Resolution", "fourier.resolution: band limit and p-grid chosen for a tolerance.",
                   [Key("tolerance", N(), required=True)])
Window = _spec("Window", "fourier.window as a mapping: kind and its parameters.", [
    Key("kind", Choice("none", "hann", "exponential", "erfc"), required=True), Key("alpha", N()),
    Key("order", N()), Key("centre", N()), Key("width", N())])
Fourier = _spec("Fourier", "fourier: band limit, p-grid, frame, error control.", [
    Key("band_limit", I(), 10), Key("p_grid", Nested(PaperUniform, Trapezoid, GaussLegendre)),
    Key("frame", Choice("base", "tool"), "base"), Key("resolution", Nested(Resolution)),
    Key("tolerance", N()), Key("p_max", N()),
    Key("window", Nested(Window, strings=("none", "hann", "exponential", "erfc"))),
    Key("singular_terms", B(), True), Key("clamp_support", B(), True),
    Key("unresolved", Choice("warn", "error"), "warn"), Key("nonnegative", B(), False)])
BruteForce = _spec("BruteForce", "methods.brute_force: K quantile samples per joint.",
                   [Key("samples_per_joint", I(), required=True)])
MonteCarlo = _spec("MonteCarlo", "methods.monte_carlo: samples and seed.",
                   [Key("samples", I(), required=True), Key("seed", I(), 1)])
Methods = _spec("Methods", "methods: which methods run.", [
    Key("fourier", B(), True), Key("brute_force", Nested(BruteForce)),
    Key("monte_carlo", Nested(MonteCarlo)), Key("gaussian_first_order", B(), False),
    Key("gaussian_second_order", B(), False), Key("exact", B(), False)])
Limits = _spec("Limits", "limits: memory (1e9 bytes; default half the memory) and seconds.",
               [Key("max_memory_gb", N()), Key("max_seconds", N(), 3600.0)])
_plane = [Key("x", Interval(), required=True), Key("y", Interval(), required=True),
          Key("count", I()), Key("x_count", I()), Key("y_count", I())]
# What the Fourier density file holds: point values at cell centres or cell averages.
_values = Key("values", Choice("point", "cell_average"))
Cartesian = _spec("Cartesian", "grids.cartesian: x, y intervals; count or x_count/y_count.",
                  _plane + [_values])
Polar = _spec("Polar", "grids.polar: r_j = (j + 1/2) r_max / r_count.", [
    Key("r_max", N(), required=True), Key("r_count", I(), required=True),
    Key("phi_count", I(), required=True), _values])
Orientation = _spec("Orientation", "grids.orientation: count cells over [-pi, pi) or range.",
                    [Key("count", I(), required=True), Key("range", Interval()), _values])
Full = _spec("Full", "grids.full: the Cartesian keys plus theta_count.",
             _plane + [Key("theta_count", I(), required=True)])
Grids = _spec("Grids", "grids: at least one.", [
    Key("cartesian", Nested(Cartesian)), Key("polar", Nested(Polar)),
    Key("orientation", Nested(Orientation)), Key("full", Nested(Full))])
Outputs = _spec("Outputs", "outputs: which files write_run_outputs() writes.",
                [Key("npy", B(), True), Key("png", B(), True), Key("report", B(), True)])
Queries = _spec("Queries", "queries: tolerance questions answered from the Fourier transform.", [
    Key("target", Nested(Target)), Key("eps", ListOf(N(), scalar_ok=True), required=True),
    Key("delta", ListOf(N(), scalar_ok=True)),
    Key("radii", ListOf(N()), lambda: [0.5, 0.9, 0.95, 0.99]),
    Key("hdr", ListOf(N()), lambda: [0.5, 0.9, 0.99]), Key("hdr_grid", I(), 201),
    Key("moments", B(), True)])


class Run(Spec):
    """A whole configuration (the top level of a file)."""

    _keys = (
        Key("name", Text(), "run"), Key("units", Nested(Units), required=True),
        Key("chain", Nested(Chain), required=True), Key("fourier", Nested(Fourier), Fourier),
        Key("methods", Nested(Methods), Methods), Key("grids", Nested(Grids), required=True),
        Key("outputs", Nested(Outputs), Outputs), Key("threads", I(), 0),
        Key("queries", Nested(Queries)), Key("limits", Nested(Limits), Limits))

    def to_run_config(self, source: str = "<python>") -> Any:
        """The C++ RunConfig, read by the configuration reader's code and rules.

        `source` names the configuration in messages; relative data files are read next to it.
        Raises ConfigError as a file with the same keys would.
        """
        return _core._run_config_from_tree(self.to_tree(), source)

    def to_sweep_config(self, source: str = "<python>") -> Any:
        """The C++ SweepConfig of a Run with a `sweep` (the reader of `kinerr sweep`; sweep.csv
        is read next to `source`). Raises ConfigError as a file with the same keys would."""
        return _core._sweep_config_from_tree(self.to_tree(), source)


# Every mapping of the schema, by its YAML path ("[]" for list items); the parity test walks it.
SPECS: dict[str, tuple[type, ...]] = {
    "": (Run,), "units": (Units,), "chain": (Chain,), "chain.base": (Pose,), "chain.tool": (Pose,),
    "chain.links[]": (Link,), "chain.links[].length_error": (NormalLength, UniformLength),
    "chain.links[].end_frame_error": (EndFrameError,),
    "chain.links[].end_frame_error.smoothing": (Smoothing,),
    "chain.links[].joint_error": (Exact, WrappedNormal, WrappedNormalPaperEq9, VonMises, Uniform,
                                  WrappedCauchy, Mixture, Empirical),
    "fourier": (Fourier,), "fourier.p_grid": (PaperUniform, Trapezoid, GaussLegendre),
    "fourier.resolution": (Resolution,), "fourier.window": (Window,), "methods": (Methods,),
    "methods.brute_force": (BruteForce,), "methods.monte_carlo": (MonteCarlo,), "limits": (Limits,),
    "grids": (Grids,), "grids.cartesian": (Cartesian,), "grids.polar": (Polar,),
    "grids.orientation": (Orientation,), "grids.full": (Full,), "outputs": (Outputs,),
    "queries": (Queries,), "queries.target": (Target,),
}


def execute(run: Any) -> Any:
    """Executes `run` as `kinerr run` would: a Run gives a RunResult, a SpatialRun a
    kinerr.spatial.SpatialResult (a Run with a sweep section: use kinerr.sweep)."""
    if isinstance(run, SpatialRun):
        from .spatial import SpatialResult

        return SpatialResult(_core.execute_spatial_run(run.to_spatial_config()))
    if not isinstance(run, Run):
        raise config_error("run", "must be a kinerr.config.Run or SpatialRun, got "
                           f"{_describe(run)}")
    return _core.execute_run(run.to_run_config())


# --- from a plain tree (e.g. a YAML file read by another parser) to the typed objects -------
_BY_FAMILY = {c._fixed["family"]: c for c in SPECS["chain.links[].joint_error"]}
_BY_RULE = {c._fixed["rule"]: c for c in SPECS["fourier.p_grid"]}
_BY_LENGTH = {c._fixed["family"]: c for c in SPECS["chain.links[].length_error"]}


def _pick(path: str, tree: dict) -> type:
    if path.endswith("joint_error") or path.endswith("components[]"):
        return _BY_FAMILY[tree.get("family", "")] if tree.get("family") in _BY_FAMILY else Exact
    if path == "fourier.p_grid":
        return _BY_RULE.get(tree.get("rule", ""), PaperUniform)
    if path == "chain.links[].length_error":
        return _BY_LENGTH.get(tree.get("family", ""), NormalLength)
    return SPECS[path][0]


def from_tree(tree: dict, path: str = "") -> Spec:
    """The typed objects of a configuration mapping (what a YAML file holds)."""
    if not isinstance(tree, dict):
        raise config_error(path or "(top level)", f"must be a mapping, got {_describe(tree)}")
    cls = _pick(path, tree)
    if not path and isinstance(tree.get("chain"), dict) and any(
            k in tree["chain"] for k in ("dh", "poe", "urdf")):
        return build_from_tree(tree, SpatialRun)
    kwargs = {}
    for name, value in tree.items():
        if name in cls._fixed:
            continue
        child = f"{path}.{name}" if path else name
        if child == "sweep" and isinstance(value, dict):
            value = build_from_tree(value, Sweep, "sweep")
        elif isinstance(value, dict) and (child in SPECS or child.endswith("joint_error")):
            value = from_tree(value, child)
        elif isinstance(value, list) and child == "chain.links":
            value = [from_tree(v, "chain.links[]") for v in value]
        elif isinstance(value, list) and name == "components":
            value = [Component(weight=v.get("weight"),
                               error=from_tree({k: x for k, x in v.items() if k != "weight"},
                                               f"{path}.components[]")) for v in value]
        kwargs[name] = value
    return cls(**kwargs)


# The spatial-arm and sweep objects live in config_spatial (which builds on the kinds above) and
# are part of this namespace; `sweep` is a key of the top level read by `kinerr sweep` only.
from .config_spatial import *  # noqa: E402,F401,F403
from .config_spatial import SpatialRun, Sweep, build_from_tree  # noqa: E402
from . import config_spatial as _spatial  # noqa: E402

__all__ += _spatial.__all__
Run._keys = Run._keys + (Key("sweep", Nested(Sweep), doc="kinerr sweep only"),)
