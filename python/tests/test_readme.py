"""README.md's Python example, extracted and run as it stands (from the repository root)."""

import re
import subprocess
import sys

MARKER = "<!-- python/tests/test_readme.py runs this block from the repository root -->"


def readme_snippet(source_dir):
    text = (source_dir / "README.md").read_text()
    assert MARKER in text, "README.md lost the marked Python example"
    block = re.search(r"```python\n(.*?)```", text[text.index(MARKER):], re.S)
    return block.group(1)


def test_readme_python_example_runs(source_dir, tmp_path):
    script = tmp_path / "readme_example.py"
    script.write_text(readme_snippet(source_dir))
    run = subprocess.run([sys.executable, str(script)], cwd=source_dir, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    # Its printed numbers are the paper's Figure 2 case: the mass the paper's p-grid gives
    # (1 - 6.4^2 dp^2 / (24 pi) = 0.978, docs/conventions.md section 6) and the Fourier-to-brute
    # force gap that python/examples/paper_figure2.py bounds by 0.16.
    mass, l1 = map(float, re.search(r"mass ([\d.]+), L1 to brute force ([\d.]+)", run.stdout).groups())
    assert abs(mass - 0.9783) < 1e-3 and l1 < 0.16
    assert "run 'paper-figure2': 3 links" in run.stdout
    assert "arm.yaml: chain.links" in run.stdout  # the ConfigError's message was printed


def test_readme_config_example_runs(source_dir, tmp_path):
    """The README's kinerr.config example (typed objects, queries table, picture) runs."""
    text = (source_dir / "README.md").read_text()
    start = text.index("Everything a YAML file can say")
    block = re.search(r"```python\n(.*?)```", text[start:], re.S).group(1)
    script = tmp_path / "readme_config_example.py"
    script.write_text("import matplotlib\nmatplotlib.use('Agg')\n" + block)
    run = subprocess.run([sys.executable, str(script)], cwd=source_dir, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "monte_carlo" in run.stdout and "disc" in run.stdout  # the to_pandas() table
