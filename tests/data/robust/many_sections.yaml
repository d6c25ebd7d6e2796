# 2000 typical-section cases of a few milliseconds each (the robustness tests: a large cached
# rerun, signals while reading the cache and while computing).
study: many_sections
base: ../configs/hodges_pierce.yaml
set:
  flight.velocity: {start: 20, stop: 300, num: 8}
sweep:
  product:
    section.omega_h: {start: 30, stop: 50, num: 40}
    section.mass_ratio: {start: 15, stop: 25, num: 50}
