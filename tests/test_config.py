"""Configuration: defaults from Table 2, length laws, validation, TOML round trip."""

import dataclasses
import math

import numpy as np
import pytest

from seislvl.errors import ConfigError, DataError
from seislvl.model import (
    PRESETS,
    LVLConfig,
    config_from_dict,
    config_to_dict,
    kh_p_from_length,
    leg_mass_from_length,
    load_config,
    parse_field_value,
    save_config,
    with_fields,
)


def test_defaults_follow_table2():
    c = LVLConfig()
    assert c.total_mass_kg == 9.082
    assert c.total_inertia_kg_m2[0] == (0.237, -0.012, -0.002)
    assert c.kv_p == (3.3e6,) * 3
    assert c.leg_lengths_m == (0.0755,) * 3


def test_scalar_and_per_leg_values_are_normalised():
    c = LVLConfig(kh_g=2e5, c_g=[1e3, 2e3, 3e3])
    assert c.kh_g == (2e5, 2e5, 2e5)
    assert c.c_g == (1e3, 2e3, 3e3)
    assert c.effective_kh_p == (kh_p_from_length(0.0755),) * 3
    assert c.effective_leg_masses_kg == (leg_mass_from_length(0.0755),) * 3


def test_replace_makes_variants():
    c = LVLConfig()
    d = dataclasses.replace(c, kh_g=1e5)
    assert d.kh_g == (1e5,) * 3 and c.kh_g == (3.15e5,) * 3
    assert with_fields(c, q=60) == dataclasses.replace(c, q=60.0)


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"total_mass_kg": -1.0}, "total_mass_kg"),
        ({"total_mass_kg": 0.0}, "total_mass_kg"),
        ({"total_mass_kg": math.nan}, "total_mass_kg"),
        ({"total_mass_kg": 0.1}, "total_mass_kg/leg_masses_kg"),  # less than the legs
        ({"kh_g": -1.0}, "kh_g[0]"),
        ({"kv_p": (1e6, math.nan, 1e6)}, "kv_p[1]"),
        ({"c_g": (1.0, 1.0, -5.0)}, "c_g[2]"),
        ({"kh_p": -3.0}, "kh_p[0]"),
        ({"leg_lengths_m": (0.07, 0.08, 0.08)}, "leg_lengths_m[0]"),
        ({"leg_lengths_m": (0.08, 0.08, 0.14)}, "leg_lengths_m[2]"),
        ({"leg_lengths_m": (0.08, 0.08)}, "leg_lengths_m"),
        ({"leg_masses_kg": (0.0, 0.05, 0.05)}, "leg_masses_kg[0]"),
        ({"q": 0.0}, "q"),
        ({"q": math.nan}, "q"),
        ({"leg_circle_radius_m": 0.0}, "leg_circle_radius_m"),
        ({"leg_tube_radius_m": 0.2}, "leg_tube_radius_m"),
        ({"cg_height_m": math.inf}, "cg_height_m"),
        ({"total_inertia_kg_m2": ((1, 0.1, 0), (0, 1, 0), (0, 0, 1))}, "total_inertia_kg_m2"),
        ({"total_inertia_kg_m2": ((1, 0, 0), (0, -1, 0), (0, 0, 1))}, "total_inertia_kg_m2"),
        ({"total_inertia_kg_m2": ((1, 0), (0, 1))}, "total_inertia_kg_m2"),
        # positive definite, but smaller than the legs' share: platform inertia not PD (Eq. 11)
        (
            {"total_inertia_kg_m2": ((1e-4, 0, 0), (0, 1e-4, 0), (0, 0, 1e-4))},
            "total_inertia_kg_m2/leg_masses_kg",
        ),
        ({"kh_g": "soft"}, "kh_g"),
    ],
)
def test_invalid_values_raise_config_error_naming_field(changes, field):
    with pytest.raises(ConfigError) as info:
        LVLConfig(**changes)
    assert info.value.field == field
    assert field in str(info.value) and "allowed" in str(info.value)


def test_error_message_names_value_and_range():
    with pytest.raises(
        ConfigError,
        match=r"leg_lengths_m\[1\]: invalid value 0\.2; allowed: "
        r"0\.0755 to 0\.1345 m",
    ):
        LVLConfig(leg_lengths_m=(0.08, 0.2, 0.08))


def test_zero_and_infinite_stiffness_allowed():
    c = LVLConfig(kh_g=0.0, kv_g=math.inf, c_g=(0.0, math.inf, 1e3), q=math.inf)
    assert c.kv_g == (math.inf,) * 3


def test_unknown_field_rejected():
    with pytest.raises(ConfigError, match="stiffnes"):
        with_fields(LVLConfig(), stiffnes=1.0)
    with pytest.raises(ConfigError):
        config_from_dict({"mass": 9.0})


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_toml_round_trip_is_exact(tmp_path, name):
    config = PRESETS[name].config
    path = tmp_path / "c.toml"
    save_config(config, path)
    assert load_config(path) == config


def test_toml_round_trip_with_inf_and_overrides(tmp_path):
    config = LVLConfig(
        kv_g=math.inf,
        kh_g=(1e5, 0.0, 3.3e5),
        kh_p=7.9e5,
        leg_masses_kg=(0.06, 0.07, 0.08),
        q=math.inf,
        cg_height_m=0.1 / 3,
    )
    path = tmp_path / "c.toml"
    save_config(config, path)
    loaded = load_config(path)
    assert loaded == config
    assert config_to_dict(loaded) == config_to_dict(config)


def test_bad_toml_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("kh_g = [1e5,\n")
    with pytest.raises(ConfigError, match="config file"):
        load_config(path)
    with pytest.raises(DataError, match=r"config file: .*missing.toml.*an existing file"):
        load_config(tmp_path / "missing.toml")
    path.write_text("kh_g = -4.0\n")
    with pytest.raises(ConfigError, match=r"kh_g\[0\]"):
        load_config(path)


def test_parse_field_value():
    assert parse_field_value("kh_g", "1e5") == 1e5
    assert parse_field_value("kh_g", "1e5, 2e5,3e5") == (1e5, 2e5, 3e5)
    inertia = parse_field_value("total_inertia_kg_m2", "1,0,0,0,1,0,0,0,1")
    assert inertia == ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    with pytest.raises(ConfigError):
        parse_field_value("kh_g", "abc")
    with pytest.raises(ConfigError):
        parse_field_value("nope", "1")
    with pytest.raises(ConfigError):
        parse_field_value("total_inertia_kg_m2", "1,2")


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('q = "33"\n', "q"),
        ("q = true\n", "q"),
        ("kh_g = [true, true, true]\n", "kh_g"),
        ('kh_g = [1e5, "2e5", 3e5]\n', "kh_g"),
        ('total_mass_kg = "9"\n', "total_mass_kg"),
        ("total_inertia_kg_m2 = [[true, 0, 0], [0, 1, 0], [0, 0, 1]]\n", "total_inertia_kg_m2"),
        ("leg_lengths_m = 0.08\nkv_g = false\n", "kv_g"),
    ],
)
def test_toml_types_are_strict(tmp_path, text, field):
    """Text and booleans are refused, naming the field, instead of being converted."""
    path = tmp_path / "c.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=field) as info:
        load_config(path)
    assert "not text or true/false" in str(info.value)
    with pytest.raises(ConfigError, match=field):
        config_from_dict(__import__("tomllib").loads(text))


def test_numpy_numbers_are_numbers():
    c = LVLConfig(kh_g=np.float64(2e5), q=np.int64(40), c_g=np.array([1e4, 2e4, 3e4]))
    assert c.kh_g == (2e5,) * 3 and c.q == 40.0 and isinstance(c.q, float)


def test_non_utf8_config_is_one_error(tmp_path):
    path = tmp_path / "c.toml"
    path.write_bytes("# r\u00e9glage\nq = 33\n".encode("latin-1"))
    with pytest.raises(DataError, match="UTF-8") as info:
        load_config(path)
    assert "\n" not in str(info.value) and "config file" in str(info.value)


@pytest.mark.parametrize("field", ["kv_p", "kh_p", "kr_p", "kv_g", "kh_g", "c_g"])
def test_stiffness_upper_bound(field):
    from seislvl.model import STIFFNESS_MAX

    assert getattr(LVLConfig(**{field: STIFFNESS_MAX}), field) == (STIFFNESS_MAX,) * 3
    assert getattr(LVLConfig(**{field: math.inf}), field) == (math.inf,) * 3
    for bad in (1.0001 * STIFFNESS_MAX, 1e308, -math.inf, math.nan):
        with pytest.raises(ConfigError, match=rf"{field}\[0\].*1e\+12.*rigid"):
            LVLConfig(**{field: bad})


def test_q_lower_bound():
    from seislvl.model import Q_MIN

    assert LVLConfig(q=Q_MIN).q == Q_MIN and LVLConfig(q=math.inf).q == math.inf
    for bad in (0.999, 1e-308, 0.0, -1.0, math.nan, -math.inf):
        with pytest.raises(ConfigError, match="q: invalid value"):
            LVLConfig(q=bad)


def test_save_config_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text("old")
    save_config(PRESETS["fig14"].config, path)
    assert load_config(path) == PRESETS["fig14"].config and [
        p.name for p in tmp_path.iterdir()
    ] == ["c.toml"]


def _module_imports(path):
    """Modules of seislvl that ``path`` imports anywhere (at module level, type-only or inside
    a function: a lazy import is a dependency too) and the names taken from them."""
    import ast

    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("seislvl"):
            out.append((node.module, [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            out += [(a.name, []) for a in node.names if a.name.startswith("seislvl")]
    return out


def test_model_frequency_and_ground_have_no_import_cycle_nor_private_imports():
    """config no longer imports bodies lazily to dodge a cycle: the import graph of the three
    stages' modules (a package standing for the modules its __init__ imports; imports of
    other packages, such as the lazy ones of seislvl.plotting, end there) is acyclic, and no
    module takes another module's underscore name."""
    from pathlib import Path

    import seislvl

    root = Path(seislvl.__file__).parent
    graph = {}
    for pkg in ("model", "frequency", "ground"):
        for path in sorted((root / pkg).glob("*.py")):
            name = f"seislvl.{pkg}" + ("" if path.stem == "__init__" else f".{path.stem}")
            imports = _module_imports(path)
            graph[name] = {m for m, _ in imports}
            private = [(m, n) for m, names in imports for n in names if n.startswith("_")]
            assert not private, f"{name} imports private names {private}"
    state = {}

    def visit(node, stack):
        state[node] = "open"
        for nxt in graph.get(node, ()):
            if state.get(nxt) == "open":
                raise AssertionError("import cycle: " + " -> ".join([*stack, node, nxt]))
            if nxt not in state:
                visit(nxt, [*stack, node])
        state[node] = "done"

    for node in graph:
        if node not in state:
            visit(node, [])
    assert "seislvl.model.config" not in graph["seislvl.model.bodies"]


def test_preset_config_refuses_an_unknown_field_by_name():
    from seislvl.model import preset_config

    with pytest.raises(ConfigError, match="bogus"):
        preset_config("fig13", bogus=1)
    assert preset_config("fig13", q=50.0).q == 50.0
