"""What a run gives besides densities, as Python users expect: query answers with their Monte Carlo
counterparts (and a pandas table of them), the error estimate, the report, and notebook views.

These are attached to kinerr.RunResult and kinerr.GridDensity when kinerr is imported.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
from dataclasses import dataclass
from typing import Any, Optional

from . import _core


@dataclass(frozen=True)
class QueryRow:
    """One question answered by Fourier and, when the run has Monte Carlo, by Monte Carlo."""

    question: str  # disc, joint, radius, hdr
    eps: float  # disc radius (length unit); for radius/hdr: NaN
    delta: float  # orientation half-width (rad); NaN unless joint
    probability: float  # radius/hdr: requested probability; disc/joint: the Fourier answer
    fourier: float  # the value compared with Monte Carlo (for radius/hdr: the Fourier mass)
    value: float  # the answer itself: probability, radius (length unit) or area
    monte_carlo: float = math.nan
    standard_error: float = math.nan

    @property
    def z(self) -> float:
        """(Fourier - Monte Carlo) / SE; NaN without Monte Carlo or with SE 0."""
        if not self.standard_error > 0:
            return math.nan
        return (self.fourier - self.monte_carlo) / self.standard_error


class Queries:
    """The queries of a run: `answers` (kinerr.QueryAnswers from the Fourier transform),
    `monte_carlo` (kinerr.QueryMonteCarlo or None) and `rows`, one QueryRow per question."""

    def __init__(self, answers: Any, monte_carlo: Any):
        self.answers, self.monte_carlo = answers, monte_carlo
        self.disc, self.joint = answers.disc, answers.joint
        self.radii, self.hdr, self.moments = answers.radii, answers.hdr, answers.moments

    @property
    def rows(self) -> list[QueryRow]:
        a, mc, nan = self.answers, self.monte_carlo, math.nan

        def est(values: Optional[list], i: int) -> dict:
            if values is None or i >= len(values):
                return {}
            return {"monte_carlo": values[i]["value"],
                    "standard_error": values[i]["standard_error"]}

        rows = [QueryRow("disc", d.eps, nan, d.probability, d.probability, d.probability,
                         **est(mc and mc.disc, i)) for i, d in enumerate(a.disc)]
        rows += [QueryRow("joint", j.eps, j.delta, j.probability, j.probability, j.probability,
                          **est(mc and mc.joint, i)) for i, j in enumerate(a.joint)]
        rows += [QueryRow("radius", nan, nan, r.probability, r.probability, r.radius,
                          **est(mc and mc.radii, i)) for i, r in enumerate(a.radii)]
        rows += [QueryRow("hdr", nan, nan, h.probability, h.mass, h.area,
                          **est(mc and mc.hdr, i)) for i, h in enumerate(a.hdr)]
        return rows

    def to_pandas(self) -> Any:
        """A pandas DataFrame, one row per question, with the Monte Carlo columns monte_carlo,
        standard_error and z (NaN without Monte Carlo). Needs pandas (Debian python3-pandas)."""
        try:
            import pandas
        except ImportError as error:  # optional dependency
            raise ImportError("Queries.to_pandas() needs pandas (Debian: python3-pandas)") from error
        columns = ["question", "eps", "delta", "probability", "value", "fourier", "monte_carlo",
                   "standard_error", "z"]
        return pandas.DataFrame([[getattr(r, c) for c in columns] for r in self.rows],
                                columns=columns)

    def __repr__(self) -> str:
        return (f"<kinerr Queries: {len(self.disc)} disc, {len(self.joint)} joint, "
                f"{len(self.radii)} radii, {len(self.hdr)} hdr"
                f"{', with Monte Carlo' if self.monte_carlo is not None else ''}>")


def _queries(self: Any) -> Optional[Queries]:
    answers = _core._result_queries(self)
    return None if answers is None else Queries(answers, _core._result_query_monte_carlo(self))


def _report(self: Any) -> dict:
    """The report `kinerr run` writes as NAME-report.json for this result, as a dict (written by
    the same code: equal to the CLI's file for the same configuration, timings aside)."""
    return json.loads(_core._result_report_text(self))


def _error_estimate(self: Any) -> Optional[dict]:
    """fourier.tolerance's error estimate (the report's fourier_error_estimate), or None."""
    return self.report().get("fourier_error_estimate")


def _png_base64(draw: Any) -> str:
    import matplotlib
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    del matplotlib
    figure = Figure(figsize=(3.2, 2.6), dpi=72)
    FigureCanvasAgg(figure)
    draw(figure.add_subplot(1, 1, 1))
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _table(rows: list[tuple[str, Any]]) -> str:
    body = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
                   f"<td style='text-align:left'>{html.escape(str(v))}</td></tr>" for k, v in rows)
    return f"<table>{body}</table>"


def _density_rows(d: Any) -> list[tuple[str, Any]]:
    axes = ", ".join(f"{a.name}: {a.count} from {a.start:.4g} step {a.step:.4g} {a.unit}"
                     for a in d.axes)
    return [("kind", str(d.kind).split(".")[-1]), ("method", d.method), ("axes", axes),
            ("mass", f"{_core.total_mass(d):.6g}"), ("most negative", f"{_core.most_negative(d):.3g}")]


def _draw_density(d: Any, ax: Any) -> None:
    from . import plotting

    if len(d.axes) == 1:
        plotting.orientation_marginal(d, ax=ax)
    elif len(d.axes) == 2:
        plotting.position_density(d, ax=ax, colorbar=False)
    else:
        plotting.position_density(d, ax=ax, colorbar=False)


def _density_html(self: Any) -> str:
    image = _png_base64(lambda ax: _draw_density(self, ax))
    return (f"<div><b>kinerr GridDensity</b>{_table(_density_rows(self))}"
            f"<img src='data:image/png;base64,{image}'/></div>")


def _result_html(self: Any) -> str:
    rows: list[tuple[str, Any]] = [("name", self.config.name),
                                   ("links", len(self.config.chain.links))]
    for method, grids in self.densities.items():
        rows.append((method, ", ".join(f"{g} (mass {_core.total_mass(d):.4g})"
                                       for g, d in grids.items())
                     + f"; {self.seconds.get(method, math.nan):.3g} s"))
    estimate = self.error_estimate
    if estimate is not None:
        rows.append(("error estimate", json.dumps(estimate)))
    for f in self.findings:
        rows.append((f"{f['severity']}", f"{f['field']}: {f['message']}"))
    queries = self.queries
    table = ""
    if queries is not None:
        try:
            table = queries.to_pandas().to_html(index=False, float_format=lambda v: f"{v:.6g}")
        except ImportError:
            table = _table([(r.question, f"{r.value:.6g}") for r in queries.rows])
    image = ""
    picked = _thumbnail_density(self)
    if picked is not None:
        image = (f"<img src='data:image/png;base64,"
                 f"{_png_base64(lambda ax: _draw_density(picked, ax))}'/>")
    return f"<div><b>kinerr RunResult</b>{_table(rows)}{table}{image}</div>"


def _thumbnail_density(result: Any) -> Any:
    for method in ("fourier", "exact", "monte_carlo", "brute_force", "gaussian_first_order",
                   "gaussian_second_order"):
        grids = result.densities.get(method, {})
        for grid in ("cartesian", "polar", "orientation"):
            if grid in grids:
                return grids[grid]
    return None


def install() -> None:
    """Attaches the properties above to the compiled classes."""
    _core.RunResult.queries = property(_queries, doc="Queries (typed answers, rows, to_pandas) "
                                       "or None when the configuration asks none.")
    _core.RunResult.report = _report
    _core.RunResult.error_estimate = property(_error_estimate, doc=_error_estimate.__doc__)
    _core.RunResult._repr_html_ = _result_html
    _core.GridDensity._repr_html_ = _density_html
