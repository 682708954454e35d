"""Scaling of the LMI engine with the plant order: time, iterations, solves, compile share, memory.

Usage::

    python benchmarks/bench_scale.py [--cases sf_hinf,sf_hinf_riccati,sf_hinf_mingamma,riccati_sf,
                                              lqr_sdp,lqr_riccati,hinf_of]
                                     [--sizes 10,20,30] [--of-sizes 10,14] [--csv out.csv]
                                     [--plot docs/figures/scaling.png] [--rows run1.jsonl ...]

Plants (seeded, ``numpy.random.default_rng(n)``): random stable A (spectral abscissa −0.5),
3 disturbances, 3 inputs, regular performance channel ``z = [C1 x; u]`` (``D12ᵀ[C1 D12] = [0 I]``)
and, for output feedback, 3 measurements ``y = C2 x + [0 I] w``-style noise (``D21 D21ᵀ = I``).

Each case runs in its own process (so that the peak resident memory is its own) and reports wall
and CPU time (the machine is shared: CPU time is the comparable number), cvxpy compile time,
solver time, interior-point iterations, number of solves, γ (or the LQR cost) and, for the LMI
cases, the independent reference: the Riccati γ-bisection (state feedback) or the LQR gain of
the CARE. Not a test: nothing is asserted; the table goes to docs/performance.md.

State-feedback H∞ cases: ``sf_hinf`` is the default design (Riccati bracket of γ*, then one LMI
at γ_b, :func:`lmi_susp.lmi.hinf.fixed_level_state_feedback`), ``sf_hinf_riccati`` the
``route: riccati`` design (no SDP), ``sf_hinf_mingamma`` the min-γ LMI program the default used
before (:func:`lmi_susp.lmi.mixed.state_feedback_program`), ``riccati_sf`` the reference
Hamiltonian bisection alone (:func:`lmi_susp.check.riccati.hinf_sf_gamma`, ``rtol = 1e-7``).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np

CASES = ("sf_hinf", "sf_hinf_riccati", "sf_hinf_mingamma", "riccati_sf", "lqr_sdp", "lqr_riccati",
         "hinf_of")


def random_plant(n: int, *, output_feedback: bool = False):
    """The seeded benchmark plant of the module docstring."""
    from lmi_susp.plant import GeneralizedPlant

    rng = np.random.default_rng(n)
    A = rng.standard_normal((n, n))
    A -= (np.max(np.linalg.eigvals(A).real) + 0.5) * np.eye(n)
    nw, nu, nz, ny = 3, 3, 3, 3
    C1 = np.vstack([rng.standard_normal((nz, n)), np.zeros((nu, n))])
    D12 = np.vstack([np.zeros((nz, nu)), np.eye(nu)])
    B1 = rng.standard_normal((n, nw))
    if not output_feedback:
        return GeneralizedPlant.from_matrices(A, B1, rng.standard_normal((n, nu)), C1, None, None, D12)
    B1 = np.hstack([B1, np.zeros((n, ny))])
    D11 = np.zeros((nz + nu, nw + ny))
    D21 = np.hstack([np.zeros((ny, nw)), np.eye(ny)])
    return GeneralizedPlant.from_matrices(A, B1, rng.standard_normal((n, nu)), C1,
                                          rng.standard_normal((ny, n)), D11, D12, D21)


def run_case(case: str, n: int) -> dict:
    """One case in this process; returns the row (see :func:`main`)."""
    from lmi_susp.check.riccati import hinf_sf_gamma, lqr_riccati
    from lmi_susp.check.verify import verify
    from lmi_susp.lmi.h2 import lqr_sdp, lqr_weights

    P = random_plant(n, output_feedback=case == "hinf_of")
    row = {"case": case, "n": n}
    t0, c0 = time.perf_counter(), time.process_time()
    d = None
    if case in ("sf_hinf", "sf_hinf_riccati"):
        from lmi_susp.lmi.hinf import hinf_state_feedback
        d = hinf_state_feedback(P, route="riccati" if case == "sf_hinf_riccati" else "sdp")
    elif case == "sf_hinf_mingamma":
        from lmi_susp.lmi.channels import channel
        from lmi_susp.lmi.mixed import state_feedback_program
        d = state_feedback_program([P], hinf=channel(P), method="sf_hinf")
    elif case == "riccati_sf":
        row["gamma"] = hinf_sf_gamma(P, rtol=1e-7)
    elif case == "lqr_sdp":
        Q, R, N = lqr_weights(P)
        d = lqr_sdp(P.A, P.B2, Q, R, N, W=P.B1 @ P.B1.T)
    elif case == "lqr_riccati":
        Q, R, N = lqr_weights(P)
        lqr_riccati(P.A, P.B2, Q, R, N)
    elif case == "hinf_of":
        from lmi_susp.lmi.hinf_output import hinf_output_feedback
        d = hinf_output_feedback(P)
    else:
        raise ValueError(case)
    row["wall_s"] = time.perf_counter() - t0
    row["cpu_s"] = time.process_time() - c0
    if d is not None:
        row.update(status=d.status, gamma=d.gamma_opt, objective=d.objective,
                   compile_s=d.solver.setup_s if d.solver else None,
                   solver_s=d.solver.solve_s if d.solver else None,
                   iterations=d.solver.iterations if d.solver else None,
                   solves=sum(1 for a in d.solver.attempts if ": " in a) if d.solver else None)
        row["gamma_opt_source"] = d.info.get("gamma_opt_source")
        row["riccati_s"] = d.info.get("riccati_s")
        if d.ok:
            v = verify(P, d)
            row["verified"] = bool(v.get("passed"))
            row["lmi_min_eig"] = v.get("lmi_min_eig")
            row["hinf_norm"] = v.get("hinf_norm")
            row["gamma_b"] = d.gamma
        if case.startswith("sf_hinf"):
            row["riccati_gamma"] = hinf_sf_gamma(P, rtol=1e-9)
        if case == "lqr_sdp" and d.K is not None:
            Q, R, N = lqr_weights(P)
            K0, _ = lqr_riccati(P.A, P.B2, Q, R, N)
            row["gain_rel_diff"] = float(np.linalg.norm(d.K - K0) / np.linalg.norm(K0))
    row["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return row


def _child(case: str, n: int, timeout: float) -> dict:
    cmd = [sys.executable, __file__, "--child", case, str(n)]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"case": case, "n": n, "status": f"timeout {timeout:g} s"}
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
    if not lines:
        return {"case": case, "n": n, "status": "error: " + out.stderr.strip().splitlines()[-1][:120]}
    return json.loads(lines[-1])


def markdown(rows) -> str:
    keys = ["case", "n", "status", "wall_s", "cpu_s", "compile_s", "solver_s", "iterations",
            "solves", "peak_mb", "gamma", "riccati_gamma", "gamma_b", "hinf_norm", "lmi_min_eig",
            "gain_rel_diff", "verified"]
    fmt = lambda v: "" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))  # noqa: E731
    out = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    out += ["| " + " | ".join(fmt(r.get(k)) for k in keys) + " |" for r in rows]
    return "\n".join(out)


def plot(rows, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for case in CASES:
        pts = sorted((r["n"], r["cpu_s"]) for r in rows if r["case"] == case and "cpu_s" in r
                     and r.get("status") in (None, "", "optimal"))
        if pts:
            ax.loglog(*zip(*pts), "o-", label=case)
    ax.set_xlabel("states n")
    ax.set_ylabel("CPU time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--sizes", default="10,20,30")
    ap.add_argument("--of-sizes", default="10,14", help="sizes for hinf_of")
    ap.add_argument("--timeout", type=float, default=900.0)
    ap.add_argument("--csv")
    ap.add_argument("--plot")
    ap.add_argument("--rows", nargs="+", help="read rows (the JSON lines printed on stderr by "
                    "earlier runs) instead of running; for the table and plot of several runs")
    ap.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        print(json.dumps(run_case(a.child[0], int(a.child[1]))), flush=True)
        return 0
    rows = []
    for path in a.rows or []:
        with open(path) as f:
            rows += [json.loads(ln) for ln in f if ln.startswith("{")]
    for case in [] if a.rows else a.cases.split(","):
        sizes = a.of_sizes if case == "hinf_of" else a.sizes
        for n in (int(s) for s in sizes.split(",")):
            r = _child(case, n, a.timeout)
            rows.append(r)
            print(json.dumps(r), file=sys.stderr, flush=True)
    print(markdown(rows))
    if a.csv:
        import csv
        keys = sorted({k for r in rows for k in r})
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)
    if a.plot:
        plot(rows, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
