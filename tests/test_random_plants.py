"""Seeded random-plant suite for state-feedback H∞ (benchmarks/random_plants.py): 112 plants,
n = 2–14, unstable / lightly damped / badly scaled / D11 ≠ 0, each classified against the
independent Riccati γ-bisection and the closed-loop re-check (Hamiltonian H∞ norm, poles)."""

import importlib.util
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "random_plants.py"


def _suite():
    spec = importlib.util.spec_from_file_location("random_plants", _PATH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_random_plants_no_false_pass_and_no_unjustified_failure():
    mod = _suite()
    rows = [mod.classify(i) for i in range(112)]
    s = mod.summary(rows)
    assert s["false_pass"] == 0, [r for r in rows if r["class"] == "false_pass"]
    assert s["unjustified_exit1"] == 0, [r["i"] for r in rows if r["class"] == "unjustified_exit1"]


def test_random_plant_generator_is_seeded_and_covers_the_categories():
    """Same plant for the same index; the four categories in turn; the 'unstable' ones are."""
    import numpy as np

    mod = _suite()
    (P1, c1), (P2, _) = mod.random_plant(8), mod.random_plant(8)
    assert np.array_equal(P1.A, P2.A) and c1 == "unstable"
    assert [mod.random_plant(i)[1] for i in range(4)] == list(mod.CATEGORIES)
    assert np.linalg.eigvals(P1.A).real.max() > 0


def test_plant_4_high_gain_loop_is_stable_and_verified():
    """Plant 4 (n = 11, unstable): the gain at γ_b = 1.001 γ* has ‖K‖ ≈ 8e6 and a closed-loop
    pole at −0.0027 next to poles of magnitude 4e6. Independently of verify's eigenvalue test:
    the closed-loop Lyapunov equation AᵀP + PA = −I has a positive definite solution (stable),
    and the design is classified exit 0 with γ* at the Riccati optimum."""
    import numpy as np
    import scipy.linalg

    from lmi_susp.lmi.hinf import hinf_state_feedback

    mod = _suite()
    P, _ = mod.random_plant(4)
    d = hinf_state_feedback(P)
    A = np.asarray(P.close_state_feedback(d.K).A)
    L = scipy.linalg.solve_continuous_lyapunov(A.T, -np.eye(P.n))
    assert np.linalg.norm(A.T @ L + L @ A + np.eye(P.n), 2) < 1e-3
    assert np.linalg.eigvalsh(0.5 * (L + L.T)).min() > 0
    row = mod.classify(4)
    assert row["class"] == "exit0" and abs(row["gamma_rel_gap"]) < 1e-6
