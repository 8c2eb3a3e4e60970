"""The manual's reference names every key the scenario writer emits: each [table] key of every
example, and of the default scenario of every plant, supply, controller, reference, command and
external-force kind, must appear in a section of docs/reference/keys.md or scenario.md whose
heading names that table (a kind in the heading's `kind = "..."`)."""
import re
import tomllib

import pytest

import hydroservo as hs

REFERENCE_PAGES = ("keys.md", "scenario.md")


@pytest.fixture(scope="module")
def sections(source_dir):
    """(heading, body) of every section of the reference pages."""
    out = []
    for page in REFERENCE_PAGES:
        text = (source_dir / "docs" / "reference" / page).read_text(encoding="utf-8")
        parts = re.split(r"^(#+ .*)$", text, flags=re.MULTILINE)
        out += [(parts[i], parts[i + 1]) for i in range(1, len(parts) - 1, 2)]
    return out


def documented(sections, table, key, value):
    for heading, body in sections:
        if f"[{table}]" not in heading:
            continue
        if key == "kind" and f'kind = "{value}"' in heading:
            return True
        if key != "kind" and f"`{key}`" in body:
            return True
    return False


def allowed_kinds(table, extra):
    """The kinds the reader lists when it refuses one it does not know."""
    with pytest.raises(ValueError) as refused:
        hs.Scenario.from_dict({table: {"kind": "no_such_kind"}, **extra})
    allowed = str(refused.value).split("allowed: ", 1)[1]
    return re.findall(r"[a-z0-9_]+", re.sub(r"\([^)]*\)", "", allowed))  # names, not descriptions


def kind_scenarios():
    two_chamber = {"plant": {"kind": "two_chamber"}}
    yield "default", hs.Scenario()
    for kind in allowed_kinds("plant", {}):
        yield f"plant {kind}", hs.Scenario.from_dict({"plant": {"kind": kind}})
    for kind in allowed_kinds("supply", {}):
        yield f"supply {kind}", hs.Scenario.from_dict({"supply": {"kind": kind}})
    for kind in allowed_kinds("reference", {}):
        yield f"reference {kind}", hs.Scenario.from_dict({"reference": {"kind": kind}})
    open_loop = {"controller": {"kind": "open_loop"}}
    for kind in allowed_kinds("command", open_loop):
        yield f"command {kind}", hs.Scenario.from_dict({**open_loop, "command": {"kind": kind}})
    force = {"constant": {"force_n": 100.0},
             "table": {"times_s": [0.0, 1.0], "forces_n": [0.0, 100.0]},
             "workpiece": {"workpiece_position_m": 0.05}}
    for kind in allowed_kinds("external_force", two_chamber):
        table = {"kind": kind, **force.get(kind, {})}
        yield f"external_force {kind}", hs.Scenario.from_dict({**two_chamber, "external_force": table})
    for kind in (k["name"] for k in hs.controller_kinds()):
        extra = {"open_loop": {"command": {"kind": "step"}},
                 "press_cycle": {**two_chamber, "external_force": force["workpiece"] | {"kind": "workpiece"}}}
        yield f"controller {kind}", hs.Scenario.from_dict({"controller": {"kind": kind}, **extra.get(kind, {})})


def emitted_keys(scenario):
    """(table, key, value) of the scenario's TOML as the writer gives it."""
    for table, body in tomllib.loads(scenario.to_toml()).items():
        for entry in body if isinstance(body, list) else [body]:
            for key, value in entry.items():
                yield table, key, value


def test_every_emitted_key_is_documented(sections, examples):
    scenarios = list(kind_scenarios())
    scenarios += [(path.name, hs.Scenario.load(path)) for path in sorted(examples.glob("*.toml"))]
    missing = sorted({f"[{table}] {key}{' = ' + repr(value) if key == 'kind' else ''} (from {name})"
                      for name, scenario in scenarios
                      for table, key, value in emitted_keys(scenario)
                      if not documented(sections, table, key, value)})
    assert not missing, "keys the writer emits that docs/reference does not name:\n" + "\n".join(missing)
    # The check sees the kinds and tables it claims to: every table of the examples took part.
    assert len(scenarios) > 20


def test_an_undocumented_key_is_found(sections):
    assert documented(sections, "plant", "mass_kg", 9.19)
    assert not documented(sections, "plant", "no_such_key_m", 1.0)
    assert not documented(sections, "sensor", "mass_kg", 1.0)  # a key under another table's heading
