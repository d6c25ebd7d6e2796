# Sensitivity of claim R3 (body-freedom flutter near 800 ft/s, no blowing) to the assumed
# structural data the paper does not print (PAPER_RESULTS.md, the reproduction issue):
#  - the first cantilever bending frequency, 1.6-4.0 Hz (baseline 3.0 Hz), EI scaled to it,
#    GJ scaled to keep 1T = 10 x 1B (the paper's ratio);
#  - the two readings of "a ratio of wing mass to fuselage mass of 0.09":
#    (a) both wings / fuselage = 0.09 (baseline: 38.5 slug of wing, fuselage 427.7 slug);
#    (b) one wing / fuselage = 0.09 (35.6 slug per wing, m = 1.185 slug/ft, fuselage 395.1 slug).
# Inertia per length keeps the radius of gyration 0.707 b. Everything else is the baseline.
study: r03_bff_sensitivity
description: baseline aircraft, no blowing; 1B frequency 1.6-4 Hz and both wing-mass readings
base: ../configs/baseline.yaml
sweep:
  zip:
    wing.mass_per_length: [0.6416, 0.6416, 0.6416, 0.6416, 0.6416, 0.6416, 0.6416, 1.18525, 1.18525, 1.18525, 1.18525, 1.18525, 1.18525, 1.18525]
    wing.inertia_per_length: [0.7218, 0.7218, 0.7218, 0.7218, 0.7218, 0.7218, 0.7218, 1.33301, 1.33301, 1.33301, 1.33301, 1.33301, 1.33301, 1.33301]
    fuselage.mass: [427.7, 427.7, 427.7, 427.7, 427.7, 427.7, 427.7, 395.085, 395.085, 395.085, 395.085, 395.085, 395.085, 395.085]
    wing.EI: [4.24862e+6, 5.37716e+6, 6.63846e+6, 1.03726e+7, 1.49365e+7, 2.03303e+7, 2.65539e+7, 7.84865e+6, 9.93344e+6, 1.22635e+7, 1.91617e+7, 2.75929e+7, 3.7557e+7, 4.9054e+7]
    wing.GJ: [2.66084e+6, 3.36763e+6, 4.15757e+6, 6.4962e+6, 9.35453e+6, 1.27326e+7, 1.66303e+7, 4.914e+6, 6.21928e+6, 7.67813e+6, 1.19971e+7, 1.72758e+7, 2.35143e+7, 3.07125e+7]
    label: [a_1.6Hz, a_1.8Hz, a_2.0Hz, a_2.5Hz, a_3.0Hz, a_3.5Hz, a_4.0Hz, b_1.6Hz, b_1.8Hz, b_2.0Hz, b_2.5Hz, b_3.0Hz, b_3.5Hz, b_4.0Hz]
