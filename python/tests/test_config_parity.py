"""Parity of kinerr.config with the configuration schema.

* Every key of docs/config.md (the key table and the family, p-grid and window tables, and the
  tables of every later section: sweep, spatial arms, ...) has a Python spelling: a keyword
  argument of the class of its mapping (kinerr.config.SCHEMA, by section).
* Every mapping's keyword arguments are exactly the keys the C++ reader allows there: an unknown
  key is sent through the reader at each mapping and the "(allowed: ...)" list of its message is
  compared with the class (so a key added to the reader fails here until it is bound).
* Built from objects, a configuration meets the file's rules with the file's messages: the same
  bad values in YAML and as objects give the same message (less the file's "(line N)").
"""

import re

import pytest

import kinerr
from kinerr import config as kc

UNKNOWN = "zz_not_a_key"


def mapping_keys(span, path):
    """(path, key) for the keys a type-column span such as `{x: [lo, hi], count}` names."""
    while re.search(r"\[[^\[\]]*\]", span):
        span = re.sub(r"\[[^\[\]]*\]", "", span)  # lists are values, not keys
    found = set()
    nested = re.match(r"^([a-z_]+): \{(.*)\}$", span)
    if nested:  # `smoothing: {position, angle}`
        found.add((path, nested.group(1)))
        return found | mapping_keys("{" + nested.group(2) + "}", f"{path}.{nested.group(1)}")
    if re.match(r"^[a-z_]+: ", span) and "{" not in span:  # `range: [lo, hi]`
        return {(path, span.split(":")[0])}
    if not span.startswith("{"):
        return found
    for part in span.strip("{}").split(","):
        key = part.split(":")[0].strip()
        if re.fullmatch(r"[a-z_]+", key):
            found.add((path, key))
    return found


def doc_sections(source_dir):
    """docs/config.md by section: {"planar": the text before the first "## " heading, then each
    "## " section by the first `name` of its heading (else its first word, lower case)}."""
    text = (source_dir / "docs" / "config.md").read_text()
    parts = re.split(r"\n(?=## )", text)
    sections = {"planar": parts[0]}
    for part in parts[1:]:
        heading = part.splitlines()[0]
        named = re.search(r"`([a-z_0-9]+)`", heading)
        sections[named.group(1) if named else heading[3:].split()[0].lower()] = part
    return sections


def doc_keys(source_dir):
    """(mapping path, key) for every key of the planar run schema in docs/config.md."""
    text = doc_sections(source_dir)["planar"]
    keys = set()
    tables = re.split(r"\n(?=[^|\n][^\n]*\n\n?\|)", text)
    for line in text.splitlines():
        if not line.startswith("| `"):
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        first = cells[0]
        names = re.findall(r"`([^`]+)`", first)
        if names and "." in names[0] or first.startswith("`name`") or first.startswith("`threads`"):
            previous = ""
            for name in names:
                if name.startswith("."):  # `methods.monte_carlo.samples`, `.seed`
                    name = previous.rsplit(".", 1)[0] + name
                previous = name
                path, _, key = name.replace("[i]", "[]").rpartition(".")
                keys.add((path, key))
                # The type column spells a mapping's own keys: `{x, y, theta}`, `{family: normal,
                # stddev}`, `range: [lo, hi]`, `smoothing: {position, angle}`.
                here = name.replace("[i]", "[]")
                for span in re.findall(r"`([^`]+)`", cells[1]):
                    keys |= mapping_keys(span, here)
                # `x_count`/`y_count` (alternatives), "+ `theta_count`" (an extra key)
                for pair in re.findall(r"`([a-z_]+)`/`([a-z_]+)`", cells[1]):
                    keys |= {(here, k) for k in pair}
                keys |= {(here, k) for k in re.findall(r"\+ `([a-z_]+)`", cells[1])}
                if "cartesian keys" in cells[1]:
                    keys |= {(here, k) for p, k in list(keys) if p == "grids.cartesian"}
    del tables
    # The family, p-grid and window tables: the parameters column names the keys.
    sections = {"Joint error families": "chain.links[].joint_error",
                "p-grid rules": "fourier.p_grid", "Windows": "fourier.window"}
    for title, path in sections.items():
        start = text.index(title)
        block = text[start:].split("\n\n", 2)[1]
        for line in block.splitlines()[2:]:
            cells = [c.strip() for c in line.strip("|").split("|")]
            if path == "fourier.window":
                keys.add((path, "kind"))
                params = cells[2]
            else:
                params = cells[1]
            for word in re.findall(r"`([a-z_0-9]+)", params):
                keys.add((path, word))
    keys.add(("chain.links[].joint_error", "offset"))  # "Every family but exact takes an offset"
    return keys


def split_top(text):
    """Items of a comma-separated list at bracket depth 0."""
    items, depth, current = [], 0, ""
    for ch in text:
        depth += ch in "{[" and 1 or (ch in "}]" and -1 or 0)
        if ch == "," and depth == 0:
            items.append(current.strip())
            current = ""
        else:
            current += ch
    return [i for i in items + [current.strip()] if i]


def spelled_keys(value, path):
    """(path, key) pairs a value spelling names: `{k1, k2: {...}}` keys of `path`, `[{...}]` keys
    of `path[]`; upper-case names (JOINT) and symbols ([rho, phi], ...) stand for values."""
    value, keys = value.strip(), set()
    if value.startswith("{"):
        for item in split_top(value[1:-1]):
            name, _, rest = item.partition(":")
            if re.fullmatch(r"[a-z_0-9]+", name.strip()):
                keys.add((path, name.strip()))
                keys |= spelled_keys(rest, f"{path}.{name.strip()}")
    elif value.startswith("[") and value[1:].lstrip().startswith("{"):
        keys |= spelled_keys(split_top(value[1:-1])[0], f"{path}[]")
    return keys


def section_keys(text):
    """(mapping path, key) for every key a table row of a section spells: first-column spans
    `a.b.key` or `key: {spelling}` (a bare `key` after another span of its row is that span's
    sibling), and second-column spans `{spelling}` of the row's keys."""
    keys = set()
    for line in text.splitlines():
        if not line.startswith("| `"):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip("|"))]  # not at \|
        row = []
        for span in re.findall(r"`([^`]+)`", cells[0]):
            name, _, value = span.partition(":")
            name = name.strip()
            if "." not in name and row:
                name = f"{row[-1].rpartition('.')[0]}.{name}".lstrip(".")
            row.append(name)
            path, _, key = name.rpartition(".")
            keys.add((path, key))
            keys |= spelled_keys(value, name)
        for span in re.findall(r"`([^`]+)`", cells[1]) if len(cells) > 1 else []:
            if span.startswith("{"):
                for name in row:
                    keys |= spelled_keys(span, name)
    return keys


def schema_has(specs, path, key):
    """Whether the mapping at `path` has `key`. A path matches a schema path that equals it or
    ends with it (`link_error` is chain.dh[].link_error); a bare top-level name that is not a
    key of the top level may name a nested mapping (`joint_error`: a joint's error)."""
    def names(p):
        return set().union(*({k.name for k in c._keys} | set(c._fixed) for c in specs[p]))

    paths = [p for p in specs if p == path or p.endswith("." + path)] if path else [""]
    if any(key in names(p) for p in paths):
        return True
    return not path and any(p.endswith("." + key) for p in specs)


def schema_of(section):
    """The schema of a section: kinerr.config.SCHEMA[section], or kinerr.config.SECTION_SPECS (the
    convention a new section's objects follow: SWEEP_SPECS, SPATIAL_SPECS, ...); None if neither."""
    return kc.SCHEMA.get(section) or getattr(kc, f"{section.upper()}_SPECS", None)


def test_every_documented_section_key_has_a_python_spelling(source_dir):
    """Every section of docs/config.md has its schema in kinerr.config.SCHEMA, and every key its
    tables spell (sweep, spatial arms, and any section added later) has a Python spelling."""
    sections = doc_sections(source_dir)
    assert {"planar", "sweep", "spatial"} <= set(sections)
    schema = {name: schema_of(name) for name in sections}
    missing_sections = sorted(name for name, specs in schema.items() if specs is None)
    assert not missing_sections, f"config.md sections with no kinerr.config schema: {missing_sections}"
    for name, text in sections.items():
        if name == "planar":
            continue  # test_every_documented_key_has_a_python_spelling
        keys = section_keys(text)
        assert keys, f"section {name}: no key table found"
        missing = sorted(f"{p}.{k}" if p else k for p, k in keys
                         if not schema_has(schema[name], p, k))
        assert not missing, f"section {name}: documented keys with no kinerr.config spelling: {missing}"


def test_section_key_reader_sees_the_spatial_table(source_dir):
    """The generic reader finds what the spatial table spells (so it cannot pass vacuously)."""
    keys = section_keys(doc_sections(source_dir)["spatial"])
    for expected in [("chain.dh[]", "link_error"), ("chain.poe.home", "rpy"), ("chain", "tip_link"),
                     ("methods.monte_carlo.qmc", "replicates"), ("queries[]", "centre"),
                     ("chain.tool", "xyz"), ("", "threads"), ("link_error", "covariance")]:
        assert expected in keys
    assert not schema_has(kc.SCHEMA["spatial"], "chain.dh[]", "zz_not_a_key")
    assert ("sweep.picture", "radius") in section_keys(doc_sections(source_dir)["sweep"])


def python_keys(path):
    names = set()
    for cls in kc.SPECS[path]:
        names |= {k.name for k in cls._keys} | set(cls._fixed)
    if path == "chain.links[].joint_error":
        names |= {"weight"}  # mixture components: Component(weight, error)
    return names


def test_every_documented_key_has_a_python_spelling(source_dir):
    keys = doc_keys(source_dir)
    assert len(keys) > 60, "the docs' key table was not found"
    missing = sorted(f"{p}.{k}" if p else k for p, k in keys
                     if p not in kc.SPECS or k not in python_keys(p))
    assert not missing, f"documented keys with no kinerr.config spelling: {missing}"


BASE = {"units": {"length": "m", "angle": "deg"},
        "chain": {"links": [{"length": 1.0}]},
        "grids": {"polar": {"r_max": 1.0, "r_count": 4, "phi_count": 4}}}


def put(tree, path, value):
    """A copy of `tree` with `value` at `path` ("chain.links[].joint_error": the first link's)."""
    import copy

    tree = copy.deepcopy(tree)
    node = tree
    parts = [p for p in path.split(".") if p]
    for i, part in enumerate(parts):
        name, is_list = part.rstrip("[]"), part.endswith("[]")
        last = i == len(parts) - 1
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


def reader_allowed(path, cls):
    mapping = dict(cls._fixed)
    mapping[UNKNOWN] = 1
    tree = put(BASE, path, mapping) if path else dict(BASE, **{UNKNOWN: 1})
    if path == "fourier.p_grid":
        tree = put(tree, "fourier", {"p_grid": mapping})
    if path.endswith("end_frame_error.smoothing"):  # read after the samples
        tree = put(BASE, "chain.links[].end_frame_error",
                   {"samples": [[0.0, 0.0, 0.0]], "smoothing": mapping})
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr._core._run_config_from_tree(tree, "<python>")
    message = str(raised.value)
    found = re.search(r"unknown key \(allowed: ([^)]*)\)", message)
    assert found, f"{path} ({cls.__name__}): the reader did not name the allowed keys: {message}"
    return set(found.group(1).split(", "))


@pytest.mark.parametrize("path,cls", [(p, c) for p, cs in kc.SPECS.items() for c in cs],
                         ids=lambda v: v if isinstance(v, str) else v.__name__)
def test_keywords_are_the_readers_keys(path, cls):
    allowed = reader_allowed(path, cls)
    ours = {k.name for k in cls._keys} | set(cls._fixed)
    if cls is kc.Run:  # `sweep` is read by kinerr sweep (parse_sweep_config), refused by run
        ours -= {"sweep"}
    if cls is kc.Exact:  # the reader takes `offset` for every family and refuses it for exact
        ours |= {"offset"}
    assert ours == allowed, f"{path} ({cls.__name__}): Python {sorted(ours)}, reader {sorted(allowed)}"


def test_mixture_component_keys():
    tree = put(BASE, "chain.links[].joint_error",
               {"family": "mixture",
                "components": [{"weight": 1.0, "family": "von_mises", "kappa": 2, UNKNOWN: 1}]})
    with pytest.raises(kinerr.ConfigError) as raised:
        kinerr._core._run_config_from_tree(tree)
    allowed = set(re.search(r"allowed: ([^)]*)\)", str(raised.value)).group(1).split(", "))
    ours = ({"weight"} | {k.name for k in kc.VonMises._keys} | set(kc.VonMises._fixed))
    assert allowed == ours


def test_defaults_equal_the_readers():
    """A configuration with every default left out reads as the C++ defaults, and the objects
    report the docs' defaults."""
    run = kc.Run(units=kc.Units(length="m", angle="deg"), chain=kc.Chain(links=[kc.Link(length=1)]),
                 grids=kc.Grids(polar=kc.Polar(r_max=1, r_count=4, phi_count=4)))
    c = run.to_run_config()
    assert (run.name, c.name) == ("run", "run")
    assert (run.fourier.band_limit, c.fourier_spec.band_limit) == (10, 10)
    assert run.fourier.frame == "base" and run.fourier.unresolved == "warn"
    assert run.fourier.singular_terms and run.fourier.clamp_support and not run.fourier.nonnegative
    assert run.methods.fourier and c.fourier and not run.methods.exact
    assert run.threads == 0 == c.threads
    assert run.outputs.npy and run.outputs.png and run.outputs.report
    assert run.limits.max_seconds == 3600.0
    q = kc.Queries(eps=0.1)
    assert q.radii == [0.5, 0.9, 0.95, 0.99] and q.hdr == [0.5, 0.9, 0.99]
    assert q.hdr_grid == 201 and q.moments
    assert kc.GaussLegendre(p_max=10, panels=2).order == 10
    assert kc.MonteCarlo(samples=10).seed == 1
    assert kc.Chain(links=[kc.Link(length=1)]).repeat == 1


# (YAML fragment, the same as objects): each breaks one rule of docs/validation.md.
def objects(**changes):
    base = dict(units=kc.Units(length="m", angle="deg"),
                chain=kc.Chain(links=[kc.Link(length=1, joint_error=kc.WrappedNormal(stddev=5))]),
                grids=kc.Grids(orientation=kc.Orientation(count=8)))
    base.update(changes)
    return kc.Run(**base)


YAML_BASE = {"units": "{length: m, angle: deg}",
             "chain": "{links: [{length: 1, joint_error: {family: wrapped_normal, stddev: 5}}]}",
             "grids": "{orientation: {count: 8}}"}

CASES = [
    ("V-yaml-integer-range", {"fourier": "{band_limit: 513}"},
     dict(fourier=kc.Fourier(band_limit=513))),
    ("V-yaml-positive", {"chain": "{links: [{length: 1, joint_error: {family: wrapped_normal, stddev: 0}}]}"},
     dict(chain=kc.Chain(links=[kc.Link(length=1, joint_error=kc.WrappedNormal(stddev=0))]))),
    ("V-yaml-negative", {"chain": "{links: [{length: -1}]}"},
     dict(chain=kc.Chain(links=[kc.Link(length=-1)]))),
    ("V-yaml-name", {"name": "'../x'"}, dict(name="../x")),
    ("V-yaml-interval-order", {"grids": "{cartesian: {x: [1, 0], y: [0, 1], count: 4}}"},
     dict(grids=kc.Grids(cartesian=kc.Cartesian(x=[1, 0], y=[0, 1], count=4)))),
    ("V-yaml-probability", {"queries": "{eps: 0.1, radii: [1.5]}"},
     dict(queries=kc.Queries(eps=0.1, radii=[1.5]))),
    ("V-yaml-tolerance-range", {"fourier": "{tolerance: 0.9}"},
     dict(fourier=kc.Fourier(tolerance=0.9))),
    ("V-yaml-window", {"fourier": "{p_max: 10, window: {kind: exponential, alpha: 800}}"},
     dict(fourier=kc.Fourier(p_max=10, window=kc.Window(kind="exponential", alpha=800)))),
    ("V-yaml-family-parameter", {"chain": "{links: [{length: 1, joint_error: {family: uniform, width: 400}}]}"},
     dict(chain=kc.Chain(links=[kc.Link(length=1, joint_error=kc.Uniform(width=400))]))),
    ("V-yaml-empty-list", {"queries": "{eps: []}"}, dict(queries=kc.Queries(eps=[]))),
    ("V-yaml-full-turn", {"grids": "{orientation: {count: 8, range: [-200, 200]}}"},
     dict(grids=kc.Grids(orientation=kc.Orientation(count=8, range=[-200, 200])))),
    ("exclusive keys", {"fourier": "{resolution: {tolerance: 0.01}, band_limit: 10}"},
     dict(fourier=kc.Fourier(resolution=kc.Resolution(tolerance=0.01), band_limit=10))),
    ("methods", {"methods": "{fourier: false}"}, dict(methods=kc.Methods(fourier=False))),
    ("frame", {"fourier": "{frame: tool}", "grids": "{full: {x: [0, 1], y: [0, 1], count: 2, theta_count: 2}}"},
     dict(fourier=kc.Fourier(frame="tool"),
          grids=kc.Grids(full=kc.Full(x=[0, 1], y=[0, 1], count=2, theta_count=2)))),
    ("exact", {"methods": "{exact: true}", "chain": "{links: [{length: 1}], repeat: 5}"},
     dict(methods=kc.Methods(exact=True), chain=kc.Chain(links=[kc.Link(length=1)], repeat=5))),
    ("limits", {"limits": "{max_seconds: 0}"}, dict(limits=kc.Limits(max_seconds=0))),
    ("p_grid", {"fourier": "{p_grid: {rule: gauss_legendre, p_max: 10, panels: 1, order: 500}}"},
     dict(fourier=kc.Fourier(p_grid=kc.GaussLegendre(p_max=10, panels=1, order=500)))),
]


@pytest.mark.parametrize("rule,yaml_changes,object_changes", CASES, ids=[c[0] for c in CASES])
def test_objects_meet_the_files_rules_with_its_messages(rule, yaml_changes, object_changes):
    fragments = dict(YAML_BASE, **yaml_changes)
    text = "\n".join(f"{k}: {v}" for k, v in fragments.items()) + "\n"
    with pytest.raises(kinerr.ConfigError) as from_yaml:
        kinerr.parse_run_config(text, "test.yaml")
    with pytest.raises(kinerr.ConfigError) as from_objects:
        objects(**object_changes).to_run_config()
    expected = re.sub(r" \(line \d+\)", "", str(from_yaml.value)).replace("test.yaml: ", "<python>: ", 1)
    assert str(from_objects.value) == expected
    assert from_objects.value.field == re.sub(r" \(line \d+\)", "", from_yaml.value.field)


@pytest.mark.parametrize("make,field,words", [
    (lambda: kc.Link(lenght=1), "Link.lenght", "unknown keyword argument"),
    (lambda: kc.Fourier(band_limt=3), "Fourier.band_limt", "allowed: band_limit"),
    (lambda: kc.Link(length="1"), "Link.length", "must be a number, got the string '1'"),
    (lambda: kc.Fourier(band_limit=2.5), "Fourier.band_limit", "must be an integer"),
    (lambda: kc.Fourier(band_limit=True), "Fourier.band_limit", "must be an integer"),
    (lambda: kc.Methods(fourier=1), "Methods.fourier", "must be True or False"),
    (lambda: kc.Units(length="furlong", angle="deg"), "Units.length", "unknown value 'furlong'"),
    (lambda: kc.Link(length=float("nan")), "Link.length", "must be a finite number, got nan"),
    (lambda: kc.Queries(eps=[0.1, float("inf")]), "Queries.eps[1]", "finite"),
    (lambda: kc.Link(length=1, joint_error=kc.NormalLength(stddev=1)), "Link.joint_error", "must be"),
    (lambda: kc.Units(length="m"), "Units.angle", "missing required"),
    (lambda: kc.Grids(cartesian=kc.Cartesian(x=[0, 1, 2], y=[0, 1], count=3)), "Cartesian.x", "[lo, hi]"),
])
def test_bad_keyword_arguments_are_config_errors(make, field, words):
    with pytest.raises(kinerr.ConfigError) as raised:
        make()
    assert raised.value.field == field
    assert str(raised.value).startswith(field + ": ") and words in str(raised.value)


def test_bad_attribute_assignment_is_a_config_error():
    fourier = kc.Fourier()
    with pytest.raises(kinerr.ConfigError, match=r"Fourier.band_limit: must be an integer"):
        fourier.band_limit = "ten"
    with pytest.raises(kinerr.ConfigError, match=r"Fourier.bandlimit: unknown attribute"):
        fourier.bandlimit = 3
    fourier.band_limit = 12  # a change to a default nested mapping reaches the tree
    run = objects(fourier=fourier)
    run.fourier.nonnegative = True
    assert run.to_tree()["fourier"] == {"band_limit": 12, "nonnegative": True}


def test_from_tree_round_trips():
    run = objects(queries=kc.Queries(eps=[0.1, 0.2], delta=3, target=kc.Target(x=1.0)),
                  methods=kc.Methods(monte_carlo=kc.MonteCarlo(samples=100, seed=3)))
    again = kc.from_tree(run.to_tree())
    assert again == run and again.to_tree() == run.to_tree()
    mixture = kc.Mixture(components=[kc.Component(weight=0.5, error=kc.VonMises(kappa=2)),
                                     kc.Component(weight=0.5, error=kc.Uniform(width=3))])
    link = kc.Link(length=1, joint_error=mixture)
    assert kc.from_tree(link.to_tree(), "chain.links[]") == link


def test_run_config_members_hold_what_the_objects_set():
    """The C++ RunConfig built from objects carries every new member (frame, accuracy, unresolved,
    exact, queries, limits, orientation range), readable and writable from Python."""
    import math

    run = objects(fourier=kc.Fourier(p_max=20, singular_terms=False, nonnegative=True,
                                     unresolved="error"),
                  queries=kc.Queries(eps=[0.1, 0.2], delta=5, hdr=[], hdr_grid=33),
                  limits=kc.Limits(max_memory_gb=2, max_seconds=60),
                  grids=kc.Grids(orientation=kc.Orientation(count=8, range=[-90, 90])))
    c = run.to_run_config()
    a = c.fourier_spec.accuracy
    assert (a.tolerance, a.p_max, a.singular_terms, a.clamp_support, a.nonnegative) == (
        None, 20.0, False, True, True)
    assert c.fourier_spec.unresolved_error and c.fourier_spec.frame == "base" and not c.exact
    assert c.queries.eps == [0.1, 0.2] and c.queries.delta == [math.radians(5)]
    assert c.queries.hdr_probabilities == [] and c.queries.hdr_grid_count == 33
    assert (c.limits.max_memory_bytes, c.limits.max_seconds) == (2e9, 60.0)
    assert c.orientation.range == (-math.pi / 2, math.pi / 2)
    with pytest.raises(kinerr.InvalidInput, match="fourier_spec.frame"):
        c.fourier_spec.frame = "sideways"  # a struct edited in Python refuses an unknown frame
    c.fourier_spec.frame = "tool"  # the C++ rules still apply: no accurate path in the tool frame
    with pytest.raises(kinerr.InvalidInput, match="fourier_spec.accuracy"):
        kinerr.execute_run(c)
