"""Sweeps (`kinerr sweep`, docs/config.md "sweep") from Python: kinerr.sweep(run) evaluates the
run's queries at every pose of run.sweep and returns a SweepResult, the per-pose table (numpy,
pandas), the worst pose and the sidecar the CLI writes; kinerr.plotting.plot_workspace draws it.
"""

from __future__ import annotations

from typing import Any, Optional

from . import _core


class SweepResult:
    """The per-pose table of a sweep: `columns`, `values[pose, column]` (numpy, the array of
    NAME-sweep.npy), the worst pose and the picture's column."""

    def __init__(self, config: Any, table: Any):
        self.config, self.table = config, table
        self.columns: list[str] = list(table.columns)
        self.values = table.values
        self.worst_pose: int = _core.worst_pose(config, table)

    def sidecar(self) -> dict:
        """NAME-sweep.json as `kinerr sweep` writes it, as a dict."""
        return _core.sweep_sidecar(self.config, self.table)

    @property
    def picture_column(self) -> str:
        """The column the picture is coloured by (sweep.picture): p_eps_E or radius_P."""
        return self.sidecar()["worst_pose"]["by"]

    @property
    def worse_is_larger(self) -> bool:
        """True when the picture colours by a radius (larger is worse), False for P(eps)."""
        return self.picture_column.startswith("radius_")

    def column(self, name: str) -> Any:
        """One column of the table as a numpy array. Raises KeyError."""
        if name not in self.columns:
            raise KeyError(f"no column '{name}' (columns: {', '.join(self.columns)})")
        return self.values[:, self.columns.index(name)]

    def nominal_arm(self, row: int) -> list:
        """The nominal arm of the pose in `row` as [(x, y), ...] (world frame)."""
        return self.config.nominal_arm(self.table.first_pose + row)

    def to_pandas(self) -> Any:
        """The table as a DataFrame with the file's columns. Needs pandas (python3-pandas)."""
        try:
            import pandas
        except ImportError as error:  # optional dependency
            raise ImportError("SweepResult.to_pandas() needs pandas (Debian: python3-pandas)") \
                from error
        frame = pandas.DataFrame(self.values, columns=self.columns)
        for name in ("pose", "warnings"):
            frame[name] = frame[name].astype("int64")
        return frame

    def __len__(self) -> int:
        return int(self.table.rows)

    def __repr__(self) -> str:
        return (f"<kinerr SweepResult '{self.config.run.name}': {len(self)} poses, worst pose "
                f"{int(self.column('pose')[self.worst_pose])} by {self.picture_column}>")

    def _repr_html_(self) -> str:
        from .results import _png_base64, _table
        from . import plotting

        rows = [("name", self.config.run.name), ("poses", len(self)),
                ("pose source", self.config.kind), ("picture", self.picture_column),
                ("worst pose", int(self.column("pose")[self.worst_pose]))]
        image = _png_base64(lambda ax: plotting.plot_workspace(self, ax=ax, colorbar=False))
        return (f"<div><b>kinerr SweepResult</b>{_table(rows)}"
                f"<img src='data:image/png;base64,{image}'/></div>")


def sweep(run: Any, sweep: Optional[Any] = None, source: str = "<python>") -> SweepResult:
    """Runs the queries of `run` (a kinerr.config.Run) at every pose of its `sweep` section (or of
    `sweep`, a kinerr.config.Sweep, given here), as `kinerr sweep` does. The configuration is read
    by the sweep reader's code and rules (ConfigError with its messages); sweep.csv is read next to
    `source`."""
    from . import config

    if not isinstance(run, config.Run):
        raise config.config_error("run", f"must be a kinerr.config.Run, got {type(run).__name__}")
    if sweep is not None:
        import copy

        run = copy.copy(run)
        object.__setattr__(run, "_given", set(run._given))
        run.sweep = sweep
    sweep_config = run.to_sweep_config(source)
    return SweepResult(sweep_config, _core.run_sweep(sweep_config))
