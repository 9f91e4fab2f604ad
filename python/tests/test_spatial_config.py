"""Spatial-arm (SE(3)) and sweep configurations as kinerr.config objects.

* Every mapping's keyword arguments are exactly the keys the C++ reader allows there (an unknown
  key sent through parse_spatial_config / parse_sweep_config at each mapping; its "allowed"
  list compared with the class).
* The same bad values in YAML and as objects give the same message, less the file's "(line N)".
* Bad keyword arguments (unknown name, wrong type, NaN) raise kinerr.ConfigError naming the field.
* A spatial run built from objects gives densities with axes and provenance, typed queries and
  a pandas table; the CLI equality of every example is tests/test_examples_parity.py.
"""

import copy
import math
import re

import numpy as np
import pytest

import kinerr
from kinerr import config as kc

UNKNOWN = "zz_not_a_key"
ROW = {"a": 0.5, "alpha": 0, "d": 0, "theta": 0}
BASE = {"units": {"length": "m", "angle": "deg"},
        "chain": {"dh": [dict(ROW)]},
        "methods": {"monte_carlo": {"samples": 1000}}}


def put(tree, path, value):
    """A copy of `tree` with `value` at `path` ("a.b[]": the first item of list b)."""
    tree = copy.deepcopy(tree)
    node = tree
    parts = [p for p in path.split(".") if p]
    for i, part in enumerate(parts):
        name, is_list, last = part.rstrip("[]"), part.endswith("[]"), i == len(parts) - 1
        if is_list:
            node.setdefault(name, [{}])
            if last:
                node[name][0] = value
            else:
                node = node[name][0]
        elif last:
            node[name] = value
        else:
            node = node.setdefault(name, {})
    return tree


def allowed_in(message):
    found = re.search(r"unknown key \(allowed: ([^)]*)\)", message)
    assert found, f"the reader did not name the allowed keys: {message}"
    return set(found.group(1).split(", "))


def spatial_tree(path, cls, source_dir):
    mapping = dict(cls._fixed, **{UNKNOWN: 1})
    if path == "":
        return dict(BASE, **{UNKNOWN: 1})
    if path == "chain":
        form = {kc.DHChain: {"dh": [ROW]}, kc.PoEChain: {"poe": {"screws": [[0, 0, 0, 0, 0, 1]]}},
                kc.URDFChain: {"urdf": str(source_dir / "examples" / "arm7.urdf"),
                               "base_link": "link0", "tip_link": "flange"}}[cls]
        return put(BASE, "chain", dict(form, **{UNKNOWN: 1}))
    if path.startswith("chain.poe"):
        tree = put(BASE, "chain", {"poe": {"screws": [[0, 0, 0, 0, 0, 1]]}})
        return put(tree, path, mapping)
    if path == "chain.dh[]":
        return put(BASE, "chain.dh[]", dict(ROW, **mapping))
    if path == "chain.dh[].link_error":
        return put(BASE, "chain.dh[]", dict(ROW, link_error=mapping))
    if path == "chain.dh[].joint_error":
        return put(BASE, "chain.dh[]", dict(ROW, joint_error=mapping))
    if path == "queries[]":
        return put(BASE, "queries", [mapping])
    if path == "methods.so3_orientation":
        return put(BASE, path, mapping)
    return put(BASE, path, mapping)


SPATIAL_CASES = [(p, c) for p, cs in kc.SPATIAL_SPECS.items() for c in cs
                 if not p.endswith("joint_errors[]") and not p.endswith("joint_errors{}")
                 and not (p.endswith("joint_error") and issubclass(c, kc.JointError)
                          and c not in (kc.WrappedNormal, kc.Exact))]


@pytest.mark.parametrize("path,cls", SPATIAL_CASES,
                         ids=lambda v: v if isinstance(v, str) else v.__name__)
def test_spatial_keywords_are_the_readers_keys(path, cls, source_dir):
    """The angle families are the planar reader's own (parse_angle_error_node; its parity is
    test_config_parity.py); one of them and the length families are checked here."""
    tree = spatial_tree(path, cls, source_dir)
    if cls in (kc.NormalLength, kc.UniformLength):  # a length family needs a prismatic joint
        tree["chain"]["dh"][0]["type"] = "prismatic"
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr._core._spatial_config_from_tree(tree, "<python>")
    allowed = allowed_in(str(raised.value))
    ours = {k.name for k in cls._keys} | set(cls._fixed)
    if cls is kc.Exact:  # the reader takes `offset` for every family and refuses it for exact
        ours |= {"offset"}
    assert ours == allowed, f"{path} ({cls.__name__}): Python {sorted(ours)}, reader {sorted(allowed)}"


SWEEP_BASE = {"units": {"length": "m", "angle": "deg"},
              "chain": {"links": [{"length": 1.0,
                                   "joint_error": {"family": "wrapped_normal", "stddev": 5}}] * 2},
              "fourier": {"band_limit": 10,
                          "p_grid": {"rule": "gauss_legendre", "p_max": 20, "panels": 4}},
              "grids": {"orientation": {"count": 4}},
              "queries": {"eps": [0.2], "radii": [0.5], "hdr": []},
              "sweep": {"grid": [[0, 0, 1], [-30, 30, 3]]}}


def test_sweep_keywords_are_the_readers_keys():
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr._core._sweep_config_from_tree(put(SWEEP_BASE, f"sweep.{UNKNOWN}", 1))
    expected = re.search(r"unknown key \(expected ([^)]*)\)", str(raised.value)).group(1)
    assert {k.name for k in kc.Sweep._keys} == set(re.split(r", ", expected))
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr._core._sweep_config_from_tree(put(SWEEP_BASE, "sweep.picture", {UNKNOWN: 1}))
    spelled = set(re.findall(r"\{([a-z]+): ", str(raised.value)))
    assert {k.name for k in kc.SweepPicture._keys} == spelled == {"eps", "radius"}


def dh_run(**changes):
    base = dict(units=kc.Units(length="m", angle="deg"),
                chain=kc.DHChain(dh=[kc.DHRow(a=0.5, alpha=0, d=0, theta=0,
                                              joint_error=kc.WrappedNormal(stddev=2))] * 2,
                                 q=[10, 20]),
                methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo(samples=4000, seed=3)))
    base.update(changes)
    return kc.SpatialRun(**base)


YAML_BASE = {"units": "{length: m, angle: deg}",
             "chain": "{dh: [{a: 0.5, alpha: 0, d: 0, theta: 0, joint_error: {family: "
                      "wrapped_normal, stddev: 2}}, {a: 0.5, alpha: 0, d: 0, theta: 0, "
                      "joint_error: {family: wrapped_normal, stddev: 2}}], q: [10, 20]}",
             "methods": "{monte_carlo: {samples: 4000, seed: 3}}"}
_row = dict(a=0.5, alpha=0, d=0, theta=0)
CASES = [
    ("samples", {"methods": "{monte_carlo: {samples: 10}}"},
     dict(methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo(samples=10)))),
    ("q count", {"chain": "{dh: [{a: 1, alpha: 0, d: 0, theta: 0}], q: [1, 2]}"},
     dict(chain=kc.DHChain(dh=[kc.DHRow(a=1, alpha=0, d=0, theta=0)], q=[1, 2]))),
    ("two forms", {"chain": "{dh: [{a: 1, alpha: 0, d: 0, theta: 0}], poe: {screws: []}}"}, None),
    ("prismatic angle error",
     {"chain": "{dh: [{a: 1, alpha: 0, d: 0, theta: 0, type: prismatic, joint_error: "
               "{family: von_mises, kappa: 3}}]}"},
     dict(chain=kc.DHChain(dh=[kc.DHRow(**_row, type="prismatic",
                                        joint_error=kc.VonMises(kappa=3))]))),
    ("link covariance", {"chain": "{dh: [{a: 1, alpha: 0, d: 0, theta: 0, link_error: "
                                  "{covariance: [[1, 0], [0, 1]]}}]}"},
     dict(chain=kc.DHChain(dh=[kc.DHRow(**_row, link_error=kc.SpatialLinkError(
         covariance=[[1, 0], [0, 1]]))]))),
    ("so3 band limit", {"methods": "{monte_carlo: {samples: 1000}, so3_orientation: {band_limit: 999}}"},
     dict(methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo(samples=1000),
                                    so3_orientation=kc.SO3Orientation(band_limit=999)))),
    ("delta range", {"queries": "[{eps: 0.1, delta: 200}]"},
     dict(queries=[kc.SpatialQuery(eps=0.1, delta=200)])),
    ("angle max", {"angle_density": "{max: 0}"}, dict(angle_density=kc.AngleDensity(max=0))),
    ("urdf units", {"units": "{length: mm, angle: deg}",
                    "chain": "{urdf: x.urdf, base_link: a, tip_link: b}"},
     dict(units=kc.Units(length="mm", angle="deg"),
          chain=kc.URDFChain(urdf="x.urdf", base_link="a", tip_link="b"))),
    ("poe screw", {"chain": "{poe: {screws: [[0, 0, 1]]}}"},
     dict(chain=kc.PoEChain(poe=kc.PoE(screws=[[0, 0, 1]])))),
    ("name", {"name": "'a/b'"}, dict(name="a/b")),
]


@pytest.mark.parametrize("rule,yaml_changes,object_changes", CASES, ids=[c[0] for c in CASES])
def test_spatial_objects_meet_the_files_rules_with_its_messages(rule, yaml_changes,
                                                                object_changes):
    fragments = dict(YAML_BASE, **yaml_changes)
    text = "\n".join(f"{k}: {v}" for k, v in fragments.items()) + "\n"
    with pytest.raises(kinerr.ConfigError) as from_yaml:
        kinerr.parse_spatial_config(text, "test.yaml")
    if object_changes is None:  # not constructible as objects: one chain form per class
        return
    with pytest.raises(kinerr.ConfigError) as from_objects:
        dh_run(**object_changes).to_spatial_config()
    expected = re.sub(r" \(line \d+\)", "", str(from_yaml.value)).replace("test.yaml: ",
                                                                           "<python>: ", 1)
    assert str(from_objects.value) == expected
    assert from_objects.value.field == re.sub(r" \(line \d+\)", "", from_yaml.value.field)


SWEEP_CASES = [
    ("two sources", dict(grid=[[0, 0, 1], [0, 0, 1]], list=[[0, 0]])),
    ("grid count", dict(grid=[[0, 0, 1], [0, 10, 0]])),
    ("grid links", dict(grid=[[0, 0, 1]])),
    ("list row", dict(list=[[0, 1, 2]])),
    ("picture eps", dict(grid=[[0, 0, 1], [0, 0, 1]], picture=kc.SweepPicture(eps=0.3))),
]


def sweep_run(**sweep):
    return kc.from_tree(dict(SWEEP_BASE, sweep=kc.Sweep(**sweep).to_tree()))


@pytest.mark.parametrize("rule,sweep", SWEEP_CASES, ids=[c[0] for c in SWEEP_CASES])
def test_sweep_objects_meet_the_files_rules_with_its_messages(rule, sweep):
    import yaml

    run = sweep_run(**sweep)
    with pytest.raises(kinerr.ConfigError) as from_objects:
        kinerr.sweep(run)
    with pytest.raises(kinerr.ConfigError) as from_yaml:
        kinerr.parse_sweep_config(yaml.safe_dump(run.to_tree()), "test.yaml")
    assert str(from_objects.value) == str(from_yaml.value).replace("test.yaml: ", "<python>: ", 1)
    assert from_objects.value.field.startswith("sweep")


@pytest.mark.parametrize("make,field,words", [
    (lambda: kc.DHRow(a=1, alpha=0, d=0, theta=0, thetta=1), "DHRow.thetta", "unknown keyword"),
    (lambda: kc.DHRow(a="1", alpha=0, d=0, theta=0), "DHRow.a", "must be a number"),
    (lambda: kc.DHRow(a=float("nan"), alpha=0, d=0, theta=0), "DHRow.a", "finite"),
    (lambda: kc.DHRow(a=1, alpha=0, d=0), "DHRow.theta", "missing required"),
    (lambda: kc.DHRow(a=1, alpha=0, d=0, theta=0, type="helical"), "DHRow.type", "unknown value"),
    (lambda: kc.DHChain(dh=[kc.Link(length=1)]), "DHChain.dh[0]", "must be DHRow"),
    (lambda: kc.DHChain(dh=[], convention="craig"), "DHChain.convention", "unknown value"),
    (lambda: kc.DHChain(dh=[], q=[0, float("inf")]), "DHChain.q[1]", "finite"),
    (lambda: kc.PoE(screws=[[0, 0, 0, 0, 0, "z"]]), "PoE.screws[0][5]", "must be a number"),
    (lambda: kc.URDFChain(urdf=3, base_link="a", tip_link="b"), "URDFChain.urdf", "must be a string"),
    (lambda: kc.URDFChain(urdf="f", base_link="a", tip_link="b", q={"j1": float("nan")}),
     "URDFChain.q.j1", "finite"),
    (lambda: kc.URDFChain(urdf="f", base_link="a", tip_link="b", q=[1, 2]), "URDFChain.q",
     "must be a mapping"),
    (lambda: kc.SpatialLinkError(covariance=[[float("nan")]]), "SpatialLinkError.covariance[0][0]",
     "finite"),
    (lambda: kc.SpatialPose(xyz=[0, 0, "1"]), "SpatialPose.xyz[2]", "must be a number"),
    (lambda: kc.SpatialMonteCarlo(samples=1.5), "SpatialMonteCarlo.samples", "must be an integer"),
    (lambda: kc.SpatialMonteCarlo(sample=10), "SpatialMonteCarlo.sample", "unknown keyword"),
    (lambda: kc.Qmc(replicates="8"), "Qmc.replicates", "must be an integer"),
    (lambda: kc.SO3Orientation(), "SO3Orientation.band_limit", "missing required"),
    (lambda: kc.SpatialMethods(monte_carlo=kc.MonteCarlo(samples=10)), "SpatialMethods.monte_carlo",
     "must be SpatialMonteCarlo"),
    (lambda: kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo(), gaussian=["third"]),
     "SpatialMethods.gaussian[0]", "unknown value"),
    (lambda: kc.SpatialQuery(eps=float("nan")), "SpatialQuery.eps", "finite"),
    (lambda: kc.SpatialQuery(eps=0.1, centre=[0, 0, None]), "SpatialQuery.centre[2]", "must be"),
    (lambda: kc.AngleDensity(bins=True), "AngleDensity.bins", "must be an integer"),
    (lambda: kc.SpatialRun(units=kc.Units(length="m", angle="deg"), chain=kc.Chain(links=[]),
                           methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo())),
     "SpatialRun.chain", "must be DHChain or PoEChain or URDFChain"),
    (lambda: kc.Sweep(grid=[[0, 1, float("nan")]]), "Sweep.grid[0][2]", "finite"),
    (lambda: kc.Sweep(csv=["a.csv"]), "Sweep.csv", "must be a string"),
    (lambda: kc.Sweep(gird=[]), "Sweep.gird", "unknown keyword"),
    (lambda: kc.SweepPicture(eps="0.5"), "SweepPicture.eps", "must be a number"),
    (lambda: kc.Run(units=kc.Units(length="m", angle="deg"), chain=kc.Chain(links=[]),
                    grids=kc.Grids(), sweep={"grid": []}), "Run.sweep", "must be Sweep"),
])
def test_bad_keyword_arguments_are_config_errors(make, field, words):
    with pytest.raises(kinerr.ConfigError) as raised:
        make()
    assert raised.value.field == field
    assert str(raised.value).startswith(field + ": ") and words in str(raised.value)


def test_from_tree_round_trips_spatial(source_dir):
    import yaml

    for name in ("ur5.yaml", "panda.yaml", "arm7-urdf.yaml"):
        tree = yaml.safe_load((source_dir / "examples" / name).read_text())
        run = kc.from_tree(tree)
        assert isinstance(run, kc.SpatialRun)
        assert run.to_tree() == tree
    poe = dh_run(chain=kc.PoEChain(poe=kc.PoE(screws=[[0, 0, 0, 0, 0, 1]] * 2,
                                              home=kc.SpatialPose(xyz=[1, 0, 0]),
                                              joint_errors=[kc.VonMises(kappa=40), kc.Exact()]),
                                   q=[5, 6]))
    assert kc.from_tree(poe.to_tree()) == poe


def test_spatial_run_from_objects():
    """Densities carry axes and provenance; the queries are typed and tabulated; the report is
    the run's own (the CLI comparison is test_examples_parity.py)."""
    run = dh_run(queries=[kc.SpatialQuery(eps=0.05), kc.SpatialQuery(eps=0.1, delta=5)],
                 methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo(samples=4000, seed=3),
                                           gaussian=["first"],
                                           so3_orientation=kc.SO3Orientation(band_limit=12)),
                 angle_density=kc.AngleDensity(bins=20))
    result = kc.execute(run)
    assert isinstance(result, kinerr.spatial.SpatialResult)
    grid = {f"position-grid-{a}{s}" for a in ("xy", "xz", "yz") for s in ("", "-se")}
    assert set(result.densities) == {"angle-error-monte_carlo", "angle-error-so3", "position-xy",
                                     "position-xz", "position-yz"} | grid
    mc = result.densities["angle-error-monte_carlo"]
    assert np.asarray(mc.values).shape == (20,) and mc.axes[0].name == "omega"
    assert mc.parameters["samples"] == 4000 and len(mc.parameters["standard_error"]) == 20
    # The histogram integrates to the fraction of samples inside [0, angle_max].
    assert 0.9 < float(np.sum(mc.values) * mc.axes[0].step) <= 1.0 + 1e-12
    xy = result.densities["position-xy"]
    assert [a.name for a in xy.axes] == ["x", "y"] and xy.axes[0].unit == "m"
    rows = result.queries
    assert [r.eps for r in rows] == [0.05, 0.1] and math.isnan(rows[0].delta)
    assert rows[1].delta == pytest.approx(math.radians(5)) and 0 <= rows[1].angle_so3 <= 1
    report = result.report()
    assert rows[0].monte_carlo == report["queries"][0]["monte_carlo"]["probability"]
    assert set(rows[0].gaussian) == {"first"}
    pytest.importorskip("pandas")
    table = result.to_pandas()
    assert list(table["eps"]) == [0.05, 0.1] and "gaussian_first" in table.columns
    assert "<table>" in result._repr_html_() and "SpatialResult" in repr(result)


# The smallest valid keyword arguments of each new class (its required keys).
MINIMAL = {
    kc.SpatialLinkError: dict(covariance=[[0.0] * 6] * 6),
    kc.DHRow: dict(a=1, alpha=0, d=0, theta=0), kc.DHChain: dict(dh=[]),
    kc.PoE: dict(screws=[]), kc.PoEChain: dict(poe=kc.PoE(screws=[])),
    kc.URDFChain: dict(urdf="f", base_link="a", tip_link="b"),
    kc.SO3Orientation: dict(band_limit=8),
    kc.SpatialMethods: dict(monte_carlo=kc.SpatialMonteCarlo()),
    kc.SpatialQuery: dict(eps=0.1),
    kc.SpatialRun: dict(units=kc.Units(length="m", angle="deg"), chain=kc.DHChain(dh=[]),
                        methods=kc.SpatialMethods(monte_carlo=kc.SpatialMonteCarlo())),
}
PLANAR_CLASSES = {c for cs in kc.SPECS.values() for c in cs}
NEW_CLASSES = sorted({c for cs in list(kc.SPATIAL_SPECS.values()) + list(kc.SWEEP_SPECS.values())
                      for c in cs if c not in PLANAR_CLASSES}, key=lambda c: c.__name__)


def bad_values(kind):
    """(value, words) pairs a key of this kind refuses: a wrong type and, for numbers, NaN."""
    if isinstance(kind, (kc.ListOf, kc.MappingOf)):
        inner = bad_values(kind.item)
        wrap = (lambda v: {"j": v}) if isinstance(kind, kc.MappingOf) else (lambda v: [v])
        return [(7, "must be")] + [(wrap(v), w) for v, w in inner]
    if isinstance(kind, kc.Nested):
        return [(7, "must be")]
    if isinstance(kind, kc.Text):
        return [(7, "must be a string")]
    if isinstance(kind, kc.Bool):
        return [(1, "must be True or False")]
    if isinstance(kind, (kc.Number, kc.Integer)):
        return [("1", "must be a"), (float("nan"), "finite")]
    raise AssertionError(f"no bad values for {kind!r}")


@pytest.mark.parametrize("cls", NEW_CLASSES, ids=lambda c: c.__name__)
def test_every_new_class_refuses_bad_keywords(cls):
    """Each spatial and sweep class: an unknown name, and per key a wrong type and NaN, raise
    ConfigError naming the field (as keyword arguments and as attributes)."""
    with pytest.raises(kinerr.ConfigError) as raised:
        cls(**MINIMAL.get(cls, {}), zz_unknown=1)
    assert raised.value.field == f"{cls.__name__}.zz_unknown"
    checked = 0
    for key in cls._keys:
        for value, words in bad_values(key.kind):
            with pytest.raises(kinerr.ConfigError) as raised:
                cls(**dict(MINIMAL.get(cls, {}), **{key.name: value}))
            assert raised.value.field.startswith(f"{cls.__name__}.{key.name}"), raised.value
            assert words in str(raised.value), str(raised.value)
            obj = cls(**MINIMAL.get(cls, {}))
            with pytest.raises(kinerr.ConfigError):
                setattr(obj, key.name, value)
            checked += 1
    assert checked >= len(cls._keys)


def test_the_new_classes_are_all_checked():
    assert len(NEW_CLASSES) == 17 and kc.SpatialRun in NEW_CLASSES and kc.Sweep in NEW_CLASSES


def test_spatial_defaults_equal_the_readers():
    """A spatial configuration with every default left out reads as the C++ defaults, and the
    objects report the same defaults."""
    run = kc.SpatialRun(**MINIMAL[kc.SpatialRun])
    run.chain = kc.DHChain(dh=[kc.DHRow(a=1, alpha=0, d=0, theta=0)])
    c = run.to_spatial_config()
    mc = run.methods.monte_carlo
    assert (run.name, c.name) == ("run", "run")
    assert (mc.samples, mc.seed) == (c.samples, c.seed) == (1_000_000, 1)
    assert run.threads == c.threads == 0 and not c.qmc
    assert kc.Qmc().replicates == c.replicates == 16
    assert kc.AngleDensity().bins == c.angle_bins == 90 and c.angle_max is None
    assert run.outputs.npy == c.npy and run.outputs.png == c.png and run.outputs.report == c.report
    assert run.chain.convention == "standard" and c.description == "dh standard"
    assert run.chain.dh[0].type == "revolute"
    assert c.gaussian_orders == [] and c.so3_band_limit is None and c.queries == 0
    given = kc.SpatialRun(**dict(MINIMAL[kc.SpatialRun], chain=run.chain, threads=2,
                                 methods=kc.SpatialMethods(
                                     monte_carlo=kc.SpatialMonteCarlo(samples=5000, seed=9,
                                                                      qmc=kc.Qmc(replicates=4)),
                                     gaussian=["second", "first"],
                                     so3_orientation=kc.SO3Orientation(band_limit=12)),
                                 angle_density=kc.AngleDensity(bins=30, max=45),
                                 queries=[kc.SpatialQuery(eps=0.1)] * 2))
    g = given.to_spatial_config()
    assert (g.samples, g.seed, g.threads, g.qmc, g.replicates) == (5000, 9, 2, True, 4)
    assert g.gaussian_orders == ["second", "first"] and g.so3_band_limit == 12
    assert g.angle_bins == 30 and g.angle_max == pytest.approx(math.radians(45)) and g.queries == 2
