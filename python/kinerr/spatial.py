"""The result of a spatial (SE(3)) run as Python users expect: densities as numpy arrays with axes
and provenance, the ball and angle queries (typed rows, a pandas table), the report the CLI writes,
and a notebook view. Built by kinerr.config.execute(SpatialRun(...)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Optional

from . import _core


@dataclass(frozen=True)
class SpatialQueryRow:
    """One spatial query: P(|x - x0| < eps [, angle < delta]) by Monte Carlo (with its standard
    error) and the Gaussian orders; with delta also P(angle < delta) by Monte Carlo and SO(3)."""

    eps: float  # length unit
    delta: float  # rad; NaN without
    centre: Optional[tuple]  # x0 when given (base frame, length unit)
    monte_carlo: float
    standard_error: float
    gaussian: dict = field(default_factory=dict)  # order -> probability
    angle_monte_carlo: float = math.nan  # P(angle < delta), Monte Carlo
    angle_standard_error: float = math.nan
    angle_so3: float = math.nan  # P(angle < delta), SO(3) series (methods.so3_orientation)


class SpatialResult:
    """What kinerr.config.execute() returns for a SpatialRun (wraps kinerr.SpatialRunResult)."""

    def __init__(self, raw: Any):
        self.raw = raw
        self.config = raw.config
        self._densities: Optional[dict] = None

    @property
    def densities(self) -> dict:
        """{stem: kinerr.GridDensity}: the arrays the CLI writes as NAME-STEM.npy
        (angle-error-monte_carlo, angle-error-so3, position-xy, position-xz, position-yz,
        position-grid-{xy,xz,yz} and their standard errors position-grid-{xy,xz,yz}-se), with
        their axes and their sidecars' parameters."""
        if self._densities is None:
            self._densities = self.raw.densities
        return self._densities

    @property
    def sidecars(self) -> dict:
        """{stem: dict}: the JSON sidecars NAME-STEM.json."""
        return self.raw.sidecars

    def report(self) -> dict:
        """NAME-report.json as `kinerr run` writes it (the same code), as a dict."""
        return self.raw.report()

    @property
    def seconds(self) -> float:
        return self.raw.seconds

    @property
    def nominal_joints(self) -> Any:
        """(n, 3) array: the nominal joint origins, base to tool point."""
        return self.raw.nominal_joints

    @property
    def queries(self) -> list[SpatialQueryRow]:
        rows = []
        for q in self.report().get("queries", []):
            angle = q.get("angle_below_delta", {})
            rows.append(SpatialQueryRow(
                eps=q["eps"], delta=q.get("delta", math.nan),
                centre=tuple(q["centre"]) if "centre" in q else None,
                monte_carlo=q["monte_carlo"]["probability"],
                standard_error=q["monte_carlo"]["standard_error"],
                gaussian={k: v["probability"] for k, v in q.get("gaussian", {}).items()},
                angle_monte_carlo=angle.get("monte_carlo", {}).get("probability", math.nan),
                angle_standard_error=angle.get("monte_carlo", {}).get("standard_error", math.nan),
                angle_so3=angle.get("so3", math.nan)))
        return rows

    def to_pandas(self) -> Any:
        """The queries as a DataFrame: eps, delta, monte_carlo, standard_error, one
        gaussian_ORDER column per order, angle_monte_carlo, angle_standard_error, angle_so3.
        Needs pandas (Debian python3-pandas)."""
        try:
            import pandas
        except ImportError as error:  # optional dependency
            raise ImportError("SpatialResult.to_pandas() needs pandas (Debian: python3-pandas)") \
                from error
        rows = self.queries
        orders = sorted({o for r in rows for o in r.gaussian})
        columns = (["eps", "delta", "monte_carlo", "standard_error"]
                   + [f"gaussian_{o}" for o in orders]
                   + ["angle_monte_carlo", "angle_standard_error", "angle_so3"])
        data = [[r.eps, r.delta, r.monte_carlo, r.standard_error]
                + [r.gaussian.get(o, math.nan) for o in orders]
                + [r.angle_monte_carlo, r.angle_standard_error, r.angle_so3] for r in rows]
        return pandas.DataFrame(data, columns=columns)

    def summary(self) -> str:
        """The table `kinerr run` prints."""
        return self.raw.summary()

    def __repr__(self) -> str:
        return (f"<kinerr SpatialResult '{self.config.name}': {self.config.description}, "
                f"{self.config.joints} joints, {len(self.queries)} queries>")

    def _repr_html_(self) -> str:
        from .results import _density_html, _table

        report = self.report()
        rows = [("name", self.config.name), ("chain", self.config.description),
                ("joints", self.config.joints),
                ("Monte Carlo", f"{report['monte_carlo']['samples']} samples "
                                f"({report['monte_carlo']['points']})"),
                ("seconds", f"{self.seconds:.3g}")]
        try:
            table = self.to_pandas().to_html(index=False, float_format=lambda v: f"{v:.6g}")
        except ImportError:
            table = _table([(f"eps {r.eps:g}", f"{r.monte_carlo:.6g}") for r in self.queries])
        picture = _density_html(self.densities["position-xy"])
        return f"<div><b>kinerr SpatialResult</b>{_table(rows)}{table}{picture}</div>"
