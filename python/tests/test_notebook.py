"""The tour notebook is committed with its outputs stripped (ctest python_notebook_tour executes
it with nbconvert), and it uses the typed configuration objects, not YAML text."""

import json


def test_tour_is_committed_without_outputs(source_dir):
    notebook = json.loads((source_dir / "python" / "examples" / "kinerr-tour.ipynb").read_text())
    code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    assert len(code) >= 8
    for cell in code:
        assert cell.get("outputs") == [] and cell.get("execution_count") is None, cell["source"]
    text = "".join("".join(c["source"]) for c in code)
    for needed in ("kc.Run(", "kc.Queries(", "to_pandas()", "error_estimate",
                   "kp.position_density", "kp.orientation_marginal", "kp.monte_carlo_vs_fourier"):
        assert needed in text, needed
    assert "parse_run_config" not in text and "yaml" not in text.lower()
