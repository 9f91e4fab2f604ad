#!/usr/bin/env python3
"""Checks that kinerr's includes point down the layers and form no circle.

A module is a header include/kinerr/LAYER/NAME.hpp together with src/LAYER/NAME.cpp (and the
private headers src/LAYER/NAME.hpp). Layers, lowest first: core, circle, so3, se2, se3, app.
Within a layer the modules are ranked by the pipeline stage they implement (STAGES below): a
module may include modules of lower layers and modules of its own layer with a lower rank, never
a later stage and never itself through a circle. Files outside include/ and src/ (cli, python,
tests, bench, tools, fuzz) are the layer above all and may include anything. A file listed in
PARTS (split from a module along a seam) counts as part of that module.

Usage: check_layers.py [REPO_ROOT]; prints every violation and exits 1 if there is one.
"""
import re
import sys
from pathlib import Path

LAYERS = ["core", "circle", "so3", "se2", "se3", "app"]

# Pipeline order within a layer: arm -> error models -> spectra -> product -> synthesis ->
# densities and queries -> files. A module not listed ranks after the listed ones of its layer,
# and unlisted modules of one layer must not include each other (the script says so).
STAGES = {
    "core": ["errors", "parallel_for", "parallel", "progress", "random", "i_power", "sincos",
             "simd_kernels", "quadrature", "sobol", "bessel_fit", "bessel_kernels", "bessel", "provenance", "grid"],
    "circle": ["angle", "joint_error", "joint_error_families", "line_error", "spread"],
    "so3": ["factors", "wigner", "spectrum", "marginals"],
    "se2": ["group", "lie", "link_error_models", "chain", "spectrum", "factors", "link_error",
            "factorize", "tool_frame",
            "synthesis", "exact", "resolution", "radial_window", "singular_terms", "accuracy", "gaussian", "sampling", "queries", "query_monte_carlo", "query_report",
            "diagnostics", "sensitivity"],
    "se3": ["group", "chain", "urdf", "sampling", "gaussian", "position_density", "queries"],
    "app": ["csv", "sha256", "provenance_json", "io", "output_set", "png_writer", "plot", "plot_spatial", "limits", "yaml_field", "config_chain", "config",
            "spatial", "spatial_config", "spatial_run", "resources", "fourier_setup",
            "run_densities", "cross_check", "run", "sweep", "allocate", "allocate_config"],
}

# Files that are parts of another module, split from it along a seam: they share its rank and
# may include its header (and it theirs), since together they are one stage.
PARTS = {
    ("app", "plot_canvas"): ("app", "plot"),  # the drawing pieces of plot's figures
}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)


def module_of(path, root):
    rel = path.relative_to(root).as_posix()
    m = re.match(r"(?:include/kinerr|src)/([a-z0-9_]+)/([A-Za-z0-9_]+)\.(?:hpp|cpp)$", rel)
    return PARTS.get((m.group(1), m.group(2)), (m.group(1), m.group(2))) if m else None


def target_of(name):
    m = re.match(r"(?:kinerr/)?([a-z0-9_]+)/([A-Za-z0-9_]+)\.hpp$", name)
    if m and m.group(1) in LAYERS:
        return PARTS.get((m.group(1), m.group(2)), (m.group(1), m.group(2)))
    return None


def rank(module):
    layer, name = module
    stages = STAGES.get(layer, [])
    inner = stages.index(name) if name in stages else len(stages)
    return (LAYERS.index(layer), inner)


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
    edges = {}
    problems = []
    for path in sorted(list((root / "include/kinerr").rglob("*.hpp")) +
                       list((root / "src").rglob("*.[ch]pp"))):
        source = module_of(path, root)
        if source is None:
            if path.parent.name not in ("src", "kinerr"):
                continue
            problems.append(f"{path.relative_to(root)}: not inside a layer folder")
            continue
        if source[0] not in LAYERS:
            problems.append(f"{path.relative_to(root)}: unknown layer '{source[0]}'")
            continue
        for name in INCLUDE.findall(path.read_text()):
            target = target_of(name)
            if target is None or target == source:
                continue
            edges.setdefault(source, set()).add(target)
            where = f"{path.relative_to(root)} includes {name}"
            if target[0] not in LAYERS:
                problems.append(f"{where}: unknown layer")
            elif LAYERS.index(target[0]) > LAYERS.index(source[0]):
                problems.append(f"{where}: upward include (layer {source[0]} -> {target[0]})")
            elif target[0] == source[0] and rank(target) >= rank(source):
                problems.append(f"{where}: later or unranked stage of {source[0]}/ "
                                f"({source[1]} -> {target[1]}; order in scripts/check_layers.py)")
    # Circles among modules (a circle always contains an upward edge, but say it plainly).
    state = {}

    def visit(node, stack):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                cycle = stack[stack.index(nxt):] + [nxt]
                problems.append("circle: " + " -> ".join(f"{l}/{n}" for l, n in cycle))
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            visit(node, [])
    for p in problems:
        print(p)
    print(f"check_layers: {len(edges)} modules with includes, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
