# Constrained H∞ OUTPUT feedback of the issue-12 reference quarter car (docs/constrained.md,
# "Output feedback (SGC)"): the vehicle, weights, bump energy and limits of
# problems/quarter_constrained_hinf.yaml, but the controller measures only the suspension
# deflection and the body acceleration, y = [susp_defl, body_acc] (each with a small
# sensor-noise input, which makes D21 full row rank; the noise is part of w, so the energy
# bound E covers it too). Full-order controller by the Scherer–Gahinet–Chilali change of
# variables with one common Lyapunov pair for the H∞ objective and the energy-to-peak limits.
# The force limit needs zero feedthrough from w to u: the controller is strictly proper.
# The report checks every limit by the closed-loop controllability Gramian and by the bump.
name: quarter_constrained_of
model:
  type: quarter_car
  parameter_set: constrained_ref   # m_s 972.2 kg, m_u 113.6 kg, k_s 42719.6 N/m, k_t 101115 N/m
road:                              # RMS on an ISO 8608 class-C road at 45 km/h
  type: iso8608
  class: C
  speed: 12.5
weights:
  body_acc: 1.0                    # performance output: body acceleration [m/s²]
  force: 1.0e-4                    # and 1e-4 × force [N]
synthesis:
  method: of_constrained
  constraints:
    susp_defl: 0.15                # m
    tire_load_ratio: 1.0           # k_t (z_u − z_r) / ((m_s + m_u) g)
    force: 7000.0                  # N
  bump: {height: 0.1, length: 5.0, speed: 12.5}
  backoff: 0.1                     # γ_b = 1.1 γ*: disk margin 0.23 at the force input (0.18 at 0.01)
  measurement_noise:               # sensor-noise weights (per unit noise input)
    susp_defl: 1.0e-2              # m
    body_acc: 0.1                  # m/s²
solver: clarabel
