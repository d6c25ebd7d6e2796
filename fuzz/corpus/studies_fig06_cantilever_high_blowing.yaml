# Fig. 6 / claim R2: the cantilevered wing with high blowing (C_mu M^2 = 0.004). Both readings
# of the circulatory pitch-rate couple (MODEL.md §3): the unblown slope (default) and the table
# slope of the paper's Eq. 3b.
study: fig06_cantilever_high_blowing
description: cantilevered baseline wing, high blowing, both pitch-rate-moment slopes
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  model: cantilever
sweep:
  zip:
    aero.pitch_rate_moment: [unblown, table]
    label: [unblown_pitch_rate, table_pitch_rate]
