# chute-analyze's reference set (workflows/scripts/fingerprint.py): synthetic series with known
# answers. z_COM = amp_m exp(-decay_per_s t) sin(2 pi freq_hz t) about the box centre; the flow
# speed settles as vy_final (1 - exp(-t / vy_tau_s)); white noise of deviation z_noise_m and
# vy_noise on top (seeded by the name). Each series must be classified as `regime`, decided, and a
# wave's frequency found within freq_tol_hz of freq_hz, or the fingerprint job fails.
analysis: {skip: 0.5}
series:
  - {name: wave, regime: oscillatory, freq_hz: 8.0, freq_tol_hz: 0.2, amp_m: 2.0e-3, decay_per_s: 0.0,
     vy_final: -1.5, vy_tau_s: 0.2, t_lo: 0.5, t_hi: 20.0, phi: 0.52, t_end: 10.0, dt_sample: 1.0e-3,
     z_noise_m: 1.0e-4, vy_noise: 0.05}
  - {name: fading-wave, regime: decaying, freq_hz: 5.0, freq_tol_hz: 0.3, amp_m: 2.0e-3, decay_per_s: 0.15,
     vy_final: -1.5, vy_tau_s: 0.2, t_lo: 0.5, t_hi: 20.0, phi: 0.52, t_end: 10.0, dt_sample: 1.0e-3,
     z_noise_m: 1.0e-4, vy_noise: 0.05}
  - {name: steady-flow, regime: steady, freq_hz: 3.0, freq_tol_hz: 0.3, amp_m: 0.0, decay_per_s: 0.0,
     vy_final: -1.5, vy_tau_s: 0.2, t_lo: 0.5, t_hi: 20.0, phi: 0.45, t_end: 10.0, dt_sample: 1.0e-3,
     z_noise_m: 1.0e-4, vy_noise: 0.05}
  - {name: free-fall, regime: accelerated, freq_hz: 3.0, freq_tol_hz: 0.3, amp_m: 0.0, decay_per_s: 0.0,
     vy_final: -500.0, vy_tau_s: 50.0, t_lo: 0.5, t_hi: 20.0, phi: 0.30, t_end: 10.0, dt_sample: 1.0e-3,
     z_noise_m: 1.0e-4, vy_noise: 0.05}
  - {name: jammed, regime: jammed, freq_hz: 3.0, freq_tol_hz: 0.3, amp_m: 0.0, decay_per_s: 0.0,
     vy_final: 0.0, vy_tau_s: 0.2, t_lo: 0.0, t_hi: 0.0, phi: 0.62, t_end: 10.0, dt_sample: 1.0e-3}
