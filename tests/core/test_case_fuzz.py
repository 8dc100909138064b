"""Seeded fuzz test of case loading: malformed variants of every bundled case, each of
which must end in ``error FILE:LINE: ...`` and exit 2 from ``workbench validate`` (never a
traceback, never a hang).

Every mutation is one that no valid case can contain, so "exit 2" is the only right
answer: a number replaced by NaN, infinity, a number beyond the float range, a list, a
mapping, text or an unknown unit; an unknown key in a mapping; a list-valued ``use:`` or
``preset:``; a control character or a byte that is not UTF-8 anywhere in the file; a
list or mapping as a key; a duplicate key; nesting 100 levels deeper; an alias bomb.
"""

import contextlib
import io
import re
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, event, given, seed, settings
from hypothesis import strategies as st

from workbench import cli

CASES = sorted((Path(__file__).resolve().parents[2] / "cases").rglob("*.yaml"))
VARIANTS = 400  # examples per run, spread over the cases and the mutations


def _leaves(data, path=()):
    """(path, value) of every scalar of a parsed case."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _leaves(v, path + (i,))
    else:
        yield path, data


def _mappings(data, path=()):
    if isinstance(data, dict):
        yield path
        for k, v in data.items():
            yield from _mappings(v, path + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _mappings(v, path + (i,))


def _set(data, path, value):
    for key in path[:-1]:
        data = data[key]
    data[path[-1]] = value


def _get(data, path):
    for key in path:
        data = data[key]
    return data


PARSED = {p: yaml.safe_load(p.read_text()) for p in CASES}
NUMBERS = {p: [path for path, v in _leaves(d) if isinstance(v, (int, float)) and not isinstance(v, bool)]
           for p, d in PARSED.items()}
MAPPINGS = {p: list(_mappings(d)) for p, d in PARSED.items()}
# a number's replacements, as YAML text: no field of any case takes one of these
BAD_NUMBERS = [".nan", ".inf", "-.inf", "1" + "0" * 330, "-1" + "0" * 330, "9" * 5000, "1e999", "'-1e999 m'",
               "'3 parsec'", "fast", "[1.0, [2.0]]", "{zz: 1.0}", "true"]
BOMB = ('[&a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"],\n'
        " &b [*a, *a, *a, *a, *a, *a, *a, *a, *a], &c [*b, *b, *b, *b, *b, *b, *b, *b, *b],\n"
        " &d [*c, *c, *c, *c, *c, *c, *c, *c, *c], &e [*d, *d, *d, *d, *d, *d, *d, *d, *d],\n"
        " &f [*e, *e, *e, *e, *e, *e, *e, *e, *e], &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]]")
CONTROL = [chr(c) for c in (*range(0x00, 0x09), 0x0B, 0x0C, *range(0x0E, 0x20), 0x7F)]
NOT_UTF8 = [b"\xff", b"\xfe", b"\xc3", b"\xe9", b"\x80", b"\xed\xa0\x80"]


def _dump(data) -> bytes:
    return yaml.safe_dump(data, sort_keys=False, width=100).encode()


def variant(draw, path: Path) -> bytes:
    """One malformed variant of the case at ``path`` (bytes of a file)."""
    text = path.read_text()
    data = yaml.safe_load(text)
    kind = draw(st.sampled_from(["number", "number", "number", "unknown-key", "list-use", "control",
                                 "not-utf8", "complex-key", "duplicate", "deep", "bomb"]))
    event(kind)  # pytest --hypothesis-show-statistics counts the variants of each kind
    if kind == "number":
        _set(data, draw(st.sampled_from(NUMBERS[path])), "ZZ_MARK")
        return _dump(data).replace(b"ZZ_MARK", draw(st.sampled_from(BAD_NUMBERS)).encode(), 1)
    if kind == "unknown-key":
        where = draw(st.sampled_from(MAPPINGS[path]))
        _get(data, where)["zz_not_a_key"] = 1.0
        return _dump(data)
    if kind == "list-use":
        uses = [p for p, v in _leaves(data) if p and p[-1] in ("use", "preset")]
        _set(data, draw(st.sampled_from(uses)), [draw(st.sampled_from(["nbody-rk4", "point-mass", "flyby"]))])
        return _dump(data)
    if kind == "control":
        at = draw(st.integers(0, len(text)))
        return (text[:at] + draw(st.sampled_from(CONTROL)) + text[at:]).encode()
    if kind == "not-utf8":
        raw = text.encode()
        at = draw(st.integers(0, len(raw)))
        return raw[:at] + draw(st.sampled_from(NOT_UTF8)) + raw[at:]
    if kind == "complex-key":
        key = draw(st.sampled_from(["[a, b]", "{a: 1}", "[]"]))
        return (text + f"\n? {key}\n: 1\n").encode()
    if kind == "duplicate":
        first = draw(st.sampled_from([k for k in data]))
        return (text + f"\n{first}: {yaml.safe_dump(data[first], default_flow_style=True).strip()}\n").encode()
    if kind == "deep":
        where = draw(st.sampled_from([p for p, _ in _leaves(data)]))
        _set(data, where, "DEEP")
        return _dump(data).replace(b"DEEP", b"[" * 100 + b"1" + b"]" * 100, 1)
    data.pop("reference", None)  # the bomb: 9^7 strings once expanded, from four lines
    return f"reference: {BOMB}\n".encode() + _dump(data)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@seed(20240610)
@settings(max_examples=VARIANTS, deadline=None, database=None, derandomize=False,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.data())
def test_every_malformed_variant_gets_a_located_message_and_exit_2(folder, data):
    path = data.draw(st.sampled_from(CASES), label="case")
    raw = variant(data.draw, path)
    bad = folder / f"{path.stem}.yaml"
    bad.write_bytes(raw)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(["validate", str(bad)])
    message = err.getvalue()
    assert code == 2, raw.decode(errors="replace")
    assert re.match(rf"error: {re.escape(str(bad))}:\d+: \S", message), message
    assert "Traceback" not in message and "please report" not in message, message
