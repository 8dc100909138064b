"""The documentation builds with `mkdocs build --strict` (so CI checks it: broken links,
missing pages, API reference from docstrings), and its generated pages hold what the code
says."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_docs_build_strictly(tmp_path):
    site = tmp_path / "site"
    out = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(ROOT / "mkdocs.yml"),
                          "-d", str(site)], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr[-4000:]
    case = (site / "reference" / "case" / "index.html").read_text()
    # the case reference comes from the loader: a stage's Isp in s, > 0, and the plugins' options
    assert "vehicle.stages[i].isp" in case and "cannonball-srp" in case and "eref" in case
    nbody = (site / "mapping" / "nbody" / "index.html").read_text()
    # NBODY's EREF is the integrator's eref (l. 1456), TOLER level1.tolerance (l. 1498)
    assert "model.integrator.eref" in nbody and "level1.tolerance" in nbody and "payload_ratio" in nbody
    api = (site / "reference" / "api" / "index.html").read_text()
    assert "with_values" in api and "Value" in api and "run_grid" in api
    assert "not built" in (site / "mapping" / "maestro" / "index.html").read_text()
