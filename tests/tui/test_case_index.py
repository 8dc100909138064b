"""The case browser's index (``workbench.tui.store.CaseIndex``): opening the TUI again reads
no unchanged case file; a changed text, or a change to the code the loader runs, reads the
files again; what the browser shows is the same either way."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from workbench.registry import CachedEntryPoint, Registry
from workbench.tui import store

EXAMPLE1 = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
TEXT = EXAMPLE1.read_text()


def _shown(entries):
    return [(e.rel, e.name, e.kind, e.summary, e.error) for e in entries]


@pytest.fixture
def folder(tmp_path):
    cases = tmp_path / "cases"
    (cases / "sub").mkdir(parents=True)
    (cases / "a.yaml").write_text(TEXT)
    (cases / "sub" / "bad.yml").write_text("vehicle: [\n")
    return cases


def _counting_loads(monkeypatch):
    read = []
    real = store.load_case

    def load_case(path, registry=None):
        read.append(Path(path).name)
        return real(path, registry)

    monkeypatch.setattr(store, "load_case", load_case)
    return read


def test_an_unchanged_file_is_not_read_again(folder, tmp_path, monkeypatch):
    index_file = tmp_path / "cache" / "case-index.json"
    read = _counting_loads(monkeypatch)
    first = store.discover([folder], index=store.CaseIndex(index_file, "code-1"))
    assert sorted(read) == ["a.yaml", "bad.yml"] and index_file.exists()
    assert [e.kind for e in first] == ["level 1", "invalid"] and "YAML syntax" in first[1].error
    assert first[0].summary.name.startswith("NBODY Example 1") and first[0].summary.vary == 4

    read.clear()
    again = store.discover([folder], index=store.CaseIndex(index_file, "code-1"))
    assert read == []  # both from the index, the broken file's message too
    assert _shown(again) == _shown(first)

    # a changed text is read again (alone), even with the same size and time stamp
    text = TEXT.replace("isp: 5000 s", "isp: 4000 s")
    stat = (folder / "a.yaml").stat()
    (folder / "a.yaml").write_text(text)
    os.utime(folder / "a.yaml", ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert len(text) == len(TEXT)
    store.discover([folder], index=store.CaseIndex(index_file, "code-1"))
    assert read == ["a.yaml"]

    # another fingerprint (the code changed): every file is read again
    read.clear()
    store.discover([folder], index=store.CaseIndex(index_file, "code-2"))
    assert sorted(read) == ["a.yaml", "bad.yml"]


def test_no_index_for_plugins_given_in_code_or_a_torn_file(folder, tmp_path, monkeypatch):
    read = _counting_loads(monkeypatch)
    assert Registry(extra={"forces": {"x": object}}).fingerprint() is None
    index = store.CaseIndex(tmp_path / "idx.json", None)
    store.discover([folder], index=index)
    store.discover([folder], index=index)
    assert len(read) == 4 and not (tmp_path / "idx.json").exists()

    (tmp_path / "torn.json").write_text('{"fingerprint": "c", "files": {')
    read.clear()
    entries = store.discover([folder], index=store.CaseIndex(tmp_path / "torn.json", "c"))
    assert len(read) == 2 and [e.kind for e in entries] == ["level 1", "invalid"]


def test_the_fingerprint_follows_the_plugin_sources(tmp_path, monkeypatch):
    """Editing a file of a package that provides a plugin (an editable install) changes the
    registry's fingerprint; bytecode and numba's cache (``__pycache__``) do not."""
    pkg = tmp_path / "wbfake_plugin"
    (pkg / "__pycache__").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "force.py").write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    reg = Registry()
    reg._eps["forces"]["fake"] = CachedEntryPoint("fake", "wbfake_plugin.force:X", "workbench.forces", None)
    before = reg.fingerprint()
    assert before == reg.fingerprint()
    (pkg / "__pycache__" / "force.cpython.pyc").write_bytes(b"\0")
    assert reg.fingerprint() == before
    (pkg / "force.py").write_text("X = 22\n")
    assert reg.fingerprint() != before
    assert "wbfake_plugin" not in sys.modules  # found, not imported
