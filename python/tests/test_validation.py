"""The Python rules of docs/validation.md (V-py-*), one test each: wrong types, NaN, negative and
out-of-range values, wrong array shapes and configurations built in Python are refused with an
exception of the documented type whose message names the field and the rule.
tests/test_validation.cpp checks that every V-py ID documented is tested here."""

import math

import numpy as np
import pytest

import kinerr

CONFIG = """\
name: tiny
units: {length: m, angle: deg}
chain: {links: [{length: 1, joint_error: {family: wrapped_normal, stddev: 5}}]}
fourier: {band_limit: 4}
grids: {orientation: {count: 8}}
"""


def refusal(exception_type, call):
    """Runs `call`, which must raise `exception_type`; returns the exception."""
    with pytest.raises(exception_type) as raised:
        call()
    return raised.value


def test_v_py_type():
    """V-py-type: an argument of the wrong type is a TypeError naming the parameter."""
    e = refusal(TypeError, lambda: kinerr.VonMises("wide"))
    assert "kappa" in str(e)
    e = refusal(TypeError, lambda: kinerr.parse_run_config(42))
    assert "yaml_text" in str(e)


def test_v_py_nan():
    """V-py-nan: NaN (and infinity) is refused naming the parameter."""
    e = refusal(kinerr.InvalidInput, lambda: kinerr.WrappedNormal.standard(math.nan))
    assert "stddev" in e.field and "finite" in str(e)
    e = refusal(kinerr.InvalidInput, lambda: kinerr.NormalLengthError(math.inf))
    assert "stddev" in e.field and "finite" in str(e)


def test_v_py_negative():
    """V-py-negative: a negative width or deviation is refused naming it."""
    e = refusal(kinerr.InvalidInput, lambda: kinerr.UniformBacklash(-1.0))
    assert "width" in e.field and "> 0" in str(e)
    e = refusal(kinerr.InvalidInput, lambda: kinerr.WrappedNormal.paper_eq9(-0.1))
    assert "sigma2" in e.field


def test_v_py_range():
    """V-py-range: values outside their interval (rho in (0, 1), u in (0, 1), band limit)."""
    e = refusal(kinerr.InvalidInput, lambda: kinerr.WrappedCauchy.from_rho(1.5))
    assert "rho" in e.field and "(0, 1)" in str(e)
    e = refusal(kinerr.InvalidInput, lambda: kinerr.VonMises(3.0).quantile(2.0))
    assert "u" in e.field and "(0, 1)" in str(e)
    quadrature = kinerr.RadialQuadrature.paper_uniform(0.2, 10)
    e = refusal(kinerr.InvalidInput, lambda: kinerr.SE2SpectrumPlan(kinerr.MAX_BAND_LIMIT + 1, quadrature))
    assert "band_limit" in str(e)


def test_v_py_negative_count():
    """V-py-negative-count: a negative count for an unsigned parameter is a TypeError naming it
    (never a huge unsigned number)."""
    e = refusal(TypeError, lambda: kinerr.VonMises(3.0).sample(-5))
    assert "count" in str(e)
    e = refusal(TypeError, lambda: kinerr.MonteCarloOptions(samples=-1))
    assert "samples" in str(e)


def test_v_py_shape():
    """V-py-shape: arrays of the wrong shape are refused naming the array and both shapes."""
    axes = [kinerr.Axis("x", "m", -0.75, 0.5, 4), kinerr.Axis("y", "m", -0.75, 0.5, 4)]
    e = refusal(kinerr.InvalidInput,
                lambda: kinerr.GridDensity(kinerr.GridKind.cartesian_xy, axes, values=np.zeros((3, 4))))
    assert e.field == "values" and "(3, 4)" in str(e) and "(4, 4)" in str(e)
    plan = kinerr.SE2SpectrumPlan(2, kinerr.RadialQuadrature.paper_uniform(0.5, 6))
    grid = kinerr.make_cartesian_grid(-1.0, 1.0, 4)  # the spectrum's shape is checked first
    e = refusal(kinerr.InvalidInput, lambda: kinerr.full_density(plan, np.zeros((6, 5), complex), grid))
    assert e.field == "spectrum" and "shape" in str(e)
    e = refusal(kinerr.InvalidInput, lambda: kinerr.SE2PositionDensity(plan, np.zeros((6, 3), complex), 1.0))
    assert e.field == "position_row" and "shape" in str(e)


def test_v_py_run_config():
    """V-py-run-config: a RunConfig changed in Python meets the file's rules: execute_run refuses
    it before computing, naming the member."""
    config = kinerr.parse_run_config(CONFIG)
    config.threads = -1
    e = refusal(kinerr.InvalidInput, lambda: kinerr.execute_run(config))
    assert e.field == "threads" and "[0, 4096]" in str(e)
    config = kinerr.parse_run_config(CONFIG)
    config.cartesian = kinerr.CartesianGridSpec(x_min=1.0, x_max=-1.0)
    e = refusal(kinerr.InvalidInput, lambda: kinerr.execute_run(config))
    assert e.field == "cartesian.x_max" and "x_min < x_max" in str(e)
    config = kinerr.parse_run_config(CONFIG)
    config.fourier = False
    e = refusal(kinerr.InvalidInput, lambda: kinerr.execute_run(config))
    assert e.field == "methods" and "no method" in str(e)


def test_v_py_run_name():
    """V-py-run-name: the name is a file stem: no path separators, not empty."""
    config = kinerr.parse_run_config(CONFIG)
    config.name = "../outside"
    e = refusal(kinerr.InvalidInput, lambda: kinerr.execute_run(config))
    assert e.field == "name" and "'/'" in str(e)


def test_v_py_config_error():
    """V-py-config-error: YAML errors are kinerr.ConfigError (a ValueError) with file and field."""
    e = refusal(kinerr.ConfigError, lambda: kinerr.parse_run_config(CONFIG.replace("length: 1,", "length: .nan,"), "arm.yaml"))
    assert isinstance(e, ValueError) and isinstance(e, kinerr.Error)
    assert e.file == "arm.yaml" and e.field.startswith("chain.links[0].length (line 3)")
    assert str(e).startswith("arm.yaml: chain.links[0].length (line 3): must be a finite number")
    e = refusal(kinerr.ConfigError, lambda: kinerr.parse_run_config(CONFIG + "grids: {}\n"))
    assert "duplicate key" in str(e) and e.field.startswith("grids")


def test_valid_values_still_pass():
    """The refusals above are not refusing everything: the same calls with valid values work."""
    assert kinerr.VonMises(3.0).kappa == 3.0
    assert kinerr.UniformBacklash(1.0).width == 1.0
    config = kinerr.parse_run_config(CONFIG)
    result = kinerr.execute_run(config)
    assert "orientation" in result.densities["fourier"]


def test_v_py_config_keyword():
    """V-py-config-keyword: an unknown keyword argument or attribute of a kinerr.config class."""
    from kinerr import config as kc

    e = refusal(kinerr.ConfigError, lambda: kc.Link(lenght=1))
    assert e.field == "Link.lenght" and "allowed: end_frame_error, joint_error, length" in str(e)
    link = kc.Link(length=1)
    e = refusal(kinerr.ConfigError, lambda: setattr(link, "nominal", 3))
    assert e.field == "Link.nominal"


def test_v_py_config_type():
    """V-py-config-type: a value of the wrong type for a kinerr.config key."""
    from kinerr import config as kc

    e = refusal(kinerr.ConfigError, lambda: kc.Fourier(band_limit=2.5))
    assert str(e) == "Fourier.band_limit: must be an integer, got 2.5"
    e = refusal(kinerr.ConfigError, lambda: kc.Outputs(png="yes"))
    assert e.field == "Outputs.png" and "True or False" in str(e)


def test_v_py_config_nan():
    """V-py-config-nan: NaN and infinities in kinerr.config numbers."""
    from kinerr import config as kc

    e = refusal(kinerr.ConfigError, lambda: kc.Link(length=math.nan))
    assert str(e) == "Link.length: must be a finite number, got nan"
    e = refusal(kinerr.ConfigError, lambda: kc.Pose(x=-math.inf))
    assert e.field == "Pose.x" and "finite" in str(e)


def test_v_py_config_rules():
    """V-py-config-rules: objects meet the file's rules with the file's messages."""
    from kinerr import config as kc

    run = kc.Run(units=kc.Units(length="m", angle="deg"), chain=kc.Chain(links=[kc.Link(length=1)]),
                 fourier=kc.Fourier(band_limit=513), grids=kc.Grids(orientation=kc.Orientation(count=8)))
    e = refusal(kinerr.ConfigError, run.to_run_config)
    assert str(e) == "<python>: fourier.band_limit: must lie in [0, 512], got 513"
    assert e.field == "fourier.band_limit" and e.file == "<python>"
