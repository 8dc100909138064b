"""Malformed case files: each class that once gave a traceback (or hung, or ate memory)
now gets ``file:line: key: message`` and exit 2, and ``validate`` reports every file."""

import re
import sys
import tracemalloc
from importlib.metadata import EntryPoint
from pathlib import Path

import pytest

from workbench import cli
from workbench.case import load_case, loads_case
from workbench.errors import CaseError, PluginError
from workbench.registry import Registry
from workbench.yamlio import MAX_DEPTH, MAX_EXPANDED_NODES

START = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"


def start_text(old: str = "", new: str = "") -> str:
    text = START.read_text()
    if old:
        assert old in text
        text = text.replace(old, new, 1)
    return text


def line_of(text: str, fragment: str) -> int:
    return text[:text.index(fragment)].count("\n") + 1


def fails(text: str) -> CaseError:
    with pytest.raises(CaseError) as exc:
        loads_case(text, "cases/x.yaml")
    return exc.value


def test_bytes_that_are_not_utf8_are_located(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"schema: 1\nname: caf\xe9\n")
    with pytest.raises(CaseError) as exc:
        load_case(path)
    assert str(exc.value) == f"{path}:2: not UTF-8 text: byte 0xe9 at column 10 cannot be decoded (save the file as UTF-8)"


def test_a_byte_order_mark_is_allowed(tmp_path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + START.read_bytes())
    assert load_case(path).mode == "level1"


def test_control_characters_are_located():
    err = fails("schema: 1\nname: a\x07b\n")
    assert (err.line, err.detail.split(" is ")[0]) == (2, "YAML: character #x0007 at column 8")


@pytest.mark.parametrize("key, kind", [("[a, b]", "a list"), ("{a: 1}", "a mapping")])
def test_keys_that_are_lists_or_mappings_are_located(key, kind):
    err = fails(f"schema: 1\n{key}: 1\n")
    assert (err.line, err.detail) == (2, f"a key must be a name, got {kind}")


def test_list_valued_use_and_preset_are_located():
    text = start_text("use: nbody-hybrid", "use: [nbody-hybrid]")
    err = fails(text)
    assert (err.line, err.key) == (line_of(text, "use: [nbody-hybrid]"), "level1.solver.use")
    assert "expected a solver plugin name (installed: " in err.detail and "nbody-hybrid, scipy-root" in err.detail
    text = start_text("preset: polar-rendezvous", "preset: [polar-rendezvous]")
    err = fails(text)
    assert (err.line, err.key) == (line_of(text, "preset: ["), "level1.preset")


def test_huge_integers_are_located():
    text = start_text("mass: 1000 kg", "mass: 1" + "0" * 330)  # 1e330 kg: beyond a float
    err = fails(text)
    assert (err.line, err.key) == (line_of(text, "mass: 1000"), "vehicle.stages[1].mass")
    assert err.detail == "expected a finite number, got an integer of 331 digits"
    # beyond Python's 4300-digit conversion limit the reader itself refuses it
    text = start_text("mass: 1000 kg", "mass: " + "9" * 5000)
    err = fails(text)
    assert err.line == line_of(text, "mass: 999") and err.detail == "a number of 5000 digits is out of range"


def test_deep_nesting_is_refused_at_the_limit():
    err = fails("schema: 1\nname: " + "[" * 1000 + "]" * 1000 + "\n")
    assert (err.line, err.detail) == (2, f"nesting deeper than {MAX_DEPTH} levels")


BOMB = """\
schema: 1
name: billion laughs
description: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]
reference: [&b [*a, *a, *a, *a, *a, *a, *a, *a, *a],
            &c [*b, *b, *b, *b, *b, *b, *b, *b, *b],
            &d [*c, *c, *c, *c, *c, *c, *c, *c, *c],
            &e [*d, *d, *d, *d, *d, *d, *d, *d, *d],
            &f [*e, *e, *e, *e, *e, *e, *e, *e, *e],
            &g [*f, *f, *f, *f, *f, *f, *f, *f, *f],
            &h [*g, *g, *g, *g, *g, *g, *g, *g, *g],
            &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]]
"""


def test_an_alias_bomb_is_refused_in_bounded_memory():
    # 9^9 = 387 million strings once expanded (str() of `reference` used to take 40 s and GBs)
    tracemalloc.start()
    try:
        err = fails(BOMB)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert err.detail.startswith(f"the aliases expand to more than {MAX_EXPANDED_NODES} values")
    assert err.line == 8  # the alias that crosses the limit, in &f (9^6 strings)
    assert peak < 20e6  # bytes; the expansion would need tens of GB


CASES = sorted(START.parents[1].rglob("*.yaml"))


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_libyaml_reads_what_the_marked_composer_reads(path, monkeypatch):
    """The fast path (libyaml's parser, PyYAML's C extension) gives the same data and the
    same line of every key as the pure-Python composer that checks the limits."""
    from workbench import yamlio

    text = path.read_text()
    fast = yamlio.load(text)
    monkeypatch.setattr(yamlio, "_FastLoader", None)
    slow = yamlio.load(text)
    assert fast[0] == slow[0]
    assert sorted(fast[1]._lines.values()) == sorted(slow[1]._lines.values())


def test_texts_that_could_reach_the_limits_take_the_checking_composer():
    from workbench.yamlio import _fast_enough

    assert _fast_enough(START.read_text())
    assert not _fast_enough(BOMB)  # aliases
    assert not _fast_enough("schema: 1\nname: " + "[" * 1000 + "]" * 1000 + "\n")  # brackets
    assert not _fast_enough("".join(" " * i + "- \n" for i in range(MAX_DEPTH)))  # indentation
    assert not _fast_enough("x: " + "- " * MAX_DEPTH + "1\n")  # compact sequences on one line


def test_small_aliases_still_work():
    text = start_text("  tolerance: 1.0e-4", "  tolerance: &tol 1.0e-4\n  erstar: *tol")
    case = loads_case(text, "x.yaml")
    assert case.level1.erstar == case.level1.tolerance == 1e-4


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1e999", "'1e999 kg'", "'1e306 t'"])
def test_non_finite_numbers_are_refused(value):
    text = start_text("mass: 1000 kg", f"mass: {value}")
    err = fails(text)
    assert (err.line, err.key) == (line_of(text, f"mass: {value}"), "vehicle.stages[1].mass")
    assert err.detail.startswith("expected a finite number, got ")


def test_non_finite_plugin_options_are_refused():
    text = start_text("eref: 1.0e-4", "eref: .nan")
    err = fails(text)
    assert err.key == "model.integrator.eref" and err.detail == "expected a finite number, got nan"
    text = start_text("eref: 1.0e-4", "eref: 1.0e-4\n    max_steps: 100000000000000000000000")
    err = fails(text)
    assert err.key == "model.integrator.max_steps"
    assert err.detail.startswith("expected an integer of magnitude at most 9223372036854775807")


def test_a_tolerance_of_infinity_no_longer_converges_on_the_first_trajectory():
    err = fails(start_text("tolerance: 1.0e-4", "tolerance: .inf"))
    assert err.key == "level1.tolerance" and err.detail == "expected a finite number, got inf"


def test_long_values_in_messages_are_shortened():
    text = start_text("mass: 1000 kg", "mass: [" + ", ".join(["1"] * 5000) + "]")
    err = fails(text)
    assert len(err.detail) < 700 and "characters left out" in err.detail


def test_validate_checks_every_file(tmp_path, capsys):
    bad = []
    for name, data in (("enc", b"name: caf\xe9\n"), ("ctl", b"name: a\x07\n"), ("key", b"[a]: 1\n"),
                       ("deep", b"name: " + b"[" * 200 + b"]" * 200 + b"\n")):
        path = tmp_path / f"{name}.yaml"
        path.write_bytes(data)
        bad.append(path)
    assert cli.main(["validate", *map(str, bad), str(START)]) == 2
    captured = capsys.readouterr()
    for path in bad:  # each file reported on its own line, located
        assert re.search(rf"^error: {re.escape(str(path))}:1: ", captured.err, re.M), captured.err
    assert f"{START}: ok (level1" in captured.out
    assert "Traceback" not in captured.err


def _exits_at_import(tmp_path, monkeypatch, body: str) -> EntryPoint:
    (tmp_path / "bad_plugin_mod.py").write_text(body)
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("bad_plugin_mod", None)
    return EntryPoint("exits", "bad_plugin_mod:Solver", "workbench.solvers")


@pytest.mark.parametrize("body", ["import sys\nsys.exit(3)\n", "raise BaseException('odd')\n",
                                  "raise ImportError('no numpy 3')\n"])
def test_a_plugin_that_exits_or_raises_at_import_is_reported_broken(tmp_path, monkeypatch, capsys, body):
    reg = Registry()
    reg._eps["solvers"]["exits"] = _exits_at_import(tmp_path, monkeypatch, body)
    with pytest.raises(PluginError) as exc:
        reg.get("solvers", "exits")
    assert "solver plugin 'exits' (bad_plugin_mod:Solver) failed to load: " in str(exc.value)
    # the listing goes on past it, through every later kind
    monkeypatch.setattr(cli, "default_registry", lambda: reg)
    assert cli.main(["plugins"]) == 0
    out = capsys.readouterr().out
    assert "exits: broken (solver plugin 'exits'" in out
    assert "scipy-root:" in out and "optimizers" in out and "us1962:" in out
