"""LMI synthesis and analysis on cvxpy + Clarabel.

- :mod:`.status` — the status vocabulary (``OPTIMAL``, ``INACCURATE``, …, ``SOLVED``);
- :mod:`.blocks` — symmetric part, margins, BRL matrix, min-gain back-off constraints, re-checks;
- :mod:`.assumptions` — PBH stabilisability / detectability naming the mode;
- :mod:`.size` — size and memory estimate of a program, refused when it cannot fit;
- :mod:`.solve` — solving a cvxpy problem with status checks and timings; ``solve_path``
  (settings / programs tried in turn, every attempt recorded);
- :mod:`.linesearch` — grid + golden-section search of the ε line searches;
- :mod:`.hinf` — bounded real lemma (analysis) and state-feedback H∞ / L2-gain synthesis (the
  one-vertex program of :mod:`.mixed`, pole regions and extra constraints included);
- :mod:`.h2` — LQR as an SDP and H2 state feedback;
- :mod:`.h2_riccati` — Riccati certificate of LQR / H2 state feedback where the SDP's design
  fails verification;
- :mod:`.hinf_riccati` — the game Riccati bracket of γ* and the Riccati route of state-feedback H∞;
- :mod:`.hinf_output` — full-order output-feedback H∞ synthesis (projected and SGC LMIs);
- :mod:`.hinf_output_riccati` — the Riccati route of output-feedback H∞ (sb10ad bracket,
  regularised Riccati X, Y, LMIs checked in numpy; no SDP);
- :mod:`.hinf_output_route` — ``synthesis.route`` of output-feedback H∞ (``auto``: the Riccati
  route for large regular plants, the SDP otherwise and as its fallback);
- :mod:`.reuse` — compiled cvxpy programs reused across sweep points (DPP);
- :mod:`.requirement_driven`, :mod:`.of_constrained` — redesign for margins / bandwidth, and
  constrained output feedback;
- :mod:`.dissipative` — Anubi & Crane Theorem 6.2 (seed 002);
- :mod:`.regions` — LMI pole regions;
- :mod:`.channels` — performance channels and the scaling helpers shared by the robust programs;
- :mod:`.mixed` — common-X mixed H2/H∞ and polytopic robust H∞ / H2 state feedback;
- :mod:`.dilated` — vertex-dependent Lyapunov (dilated LMIs, ε line search) robust / mixed state feedback;
- :mod:`.robust_analysis` — robust H∞ analysis of a given gain (one P over the vertices);
- :mod:`.limited_state`, :mod:`.energy_peak`, :mod:`.finite_freq` — limited-state, energy-to-peak
  and finite-frequency designs.
"""
