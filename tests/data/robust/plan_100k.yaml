# 100 000 typical-section cases: planning them takes seconds (signals while planning).
study: plan_100k
base: ../configs/hodges_pierce.yaml
sweep:
  product:
    section.omega_h: {start: 30, stop: 50, num: 1000}
    section.mass_ratio: {start: 15, stop: 25, num: 100}
