# Issue 16 with issue 12's constrained design: 7-DOF full car (Ikenaga et al. 2000), four
# actuators, ISO 8608 class C road on two independent tracks at 72 km/h. State-feedback H∞ on the
# weighted body accelerations and forces with energy-to-peak limits on every corner's travel and
# tyre-load ratio (Chen & Guo 2005, lmi/energy_peak.py). Design model without the delay states
# (road.preview false: one shape filter per wheel, 18 states); every road statistic below is on
# the true road with the exact wheelbase delay.
#
# Energy scenario: the 5 cm × 2 m cosine bump under one track at 20 m/s (verify.bump). Its track
# noise ξ = (ṙ + αv r)/√W has ∫ξ² dt = (h²π²v/(2L) + (αv)² 3h²L/(8v)) / W = 122.2
# (cases/full_car.noise_energy). Limits: the passive car's own certified bounds
# sqrt(E c W_c cᵀ) (W_c its controllability Gramian on this model: 0.1499 / 0.1341 m travel,
# 1.696 / 2.662 tyre-load ratio front / rear) rounded up. They are feasible by construction: the
# passive car (K = 0) meets them, so the program only asks the active car to be nowhere worse
# than passive in the worst case of that energy. The certified bound is a worst case over every
# noise of that energy (the bump itself peaks at 0.055 m travel, tyre ratio 1.22 front, 2.04 rear).
name: full_car_constrained
model:
  type: full_car
  params: {}
  seats: {driver: [0.0, 0.35]}
road: {class: C, speed: 20.0, pade_order: 7, max_section_delay: 0.15, preview: false}
# γ channel: a_z, 3·θ̈, φ̈ and 2e-3·u_i (the roll acceleration alone sets γ* with pitch weight 1,
# and the returned gain then lets the pitch RMS grow 7 % over passive)
weights: {acc: 1.0, pitch: 3.0, roll: 1.0, force: 2.0e-3}
synthesis:
  method: sf_constrained
  # γ_b = 1.2 γ*: the back-off solve returns the gentlest gain at that level (min ‖Y‖, X⁻¹); at
  # 1.05 γ* that solve ended inaccurate and its fallback (max LMI margin) gave a 162 Hz loop
  backoff: 0.2
  constraints:
    d_fl: 0.15                  # m
    d_fr: 0.15
    d_rl: 0.135
    d_rr: 0.135
    tyre_fl: 1.7                # dynamic / static tyre load
    tyre_fr: 1.7
    tyre_rl: 2.67
    tyre_rr: 2.67
requirements:                   # evaluated independently (check/margins; RMS on the exact-delay road)
  # vehicle defaults apply too: disk_margin ≥ 0.2, max_pole_hz ≤ 100, controller_stable
  multiloop_disk_margin: 0.2    # all four actuators at once
  max_force_rms: 200.0          # N
  rms_vs_passive: {a_z: 1.0, a_th: 1.0, a_phi: 1.0}   # comfort not worse than passive
solver: clarabel
