"""COMPleib (Leibfritz 2004) plants through the H∞ output-feedback LMI.

Default run: a fast subset — two regular plants whose SLICOT reference (sb10ad bisected to its best
verified γ, ``slicot_references.json``, computed outside this code base) the LMI must match within
1e-4, and singular plants (D21 = 0 / rank-deficient) where no Riccati reference exists and the
method must return a verified controller with an honest status. The full table is
``benchmarks/compleib_run.py`` (slow test below).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

compleib_run = pytest.importorskip("compleib_run")

if not (compleib_run.DATA / "plants.json").is_file():
    pytest.skip("COMPleib data not available", allow_module_level=True)

from lmi_susp.lmi.hinf_output import hinf_output_feedback  # noqa: E402
from lmi_susp.check.norms import hinf_norm  # noqa: E402


@pytest.fixture(scope="module")
def data():
    return compleib_run.load_plants(), compleib_run.load_refs()


@pytest.mark.parametrize("name", ["DIS5", "EB1"])
def test_regular_plants_match_slicot(data, name):
    plants, refs = data
    P = compleib_run.compleib_plant(plants[name])
    d = hinf_output_feedback(P)
    assert d.ok, d.message
    g_ref = refs[name]["hinfsyn_gamma"]
    assert d.gamma_opt == pytest.approx(g_ref, rel=1e-4)
    cl = P.close_output_feedback(d.controller)
    assert np.max(np.linalg.eigvals(np.asarray(cl.A)).real) < 0
    assert hinf_norm(cl)[0] <= d.gamma * (1 + 1e-6)


@pytest.mark.parametrize("name", ["NN16", "HE2"])
def test_singular_plants_verified_with_honest_status(data, name):
    """D21 rank-deficient: sb10ad assumptions fail (no reference), the LMI still certifies."""
    plants, refs = data
    assert not refs[name]["assumptions"]["all_hold"]
    P = compleib_run.compleib_plant(plants[name])
    row = compleib_run.run_one(name, plants[name], refs[name], max_nx=20)
    assert row["status"].startswith(("optimal", "infimal")), row
    assert row["verified"] and row["verified_norm"] <= row["gamma"] * (1 + 1e-6)
    # the verified norm is achievable, so it is an upper bound on the infimum: γ* must not be
    # far above it (it may sit slightly above when the optimum is not attained)
    assert row["gamma_opt"] <= row["verified_norm"] * (1 + 1e-2)
    assert P.D21.size and np.linalg.matrix_rank(P.D21) < P.ny


def test_oversized_plant_is_skipped_with_reason(data):
    plants, refs = data
    row = compleib_run.run_one("NN18", plants["NN18"], refs.get("NN18", {}), max_nx=130)
    assert row["status"] == "not run" and "nx = 1006 > 130" in row["note"]


@pytest.mark.slow
def test_full_compleib_table(tmp_path):
    """Every plant up to the cutoff runs without an exception and the table is written."""
    out = tmp_path / "table.md"
    assert compleib_run.main(["--out", str(out), "--json", str(tmp_path / "r.json")]) == 0
    text = out.read_text()
    assert text.count("\n| ") >= 59
