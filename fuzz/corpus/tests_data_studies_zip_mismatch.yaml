study: zip_mismatch
base: ../../../configs/baseline.yaml
sweep:
  zip:
    wing.sweep: [-45, 0, 45]
    fuselage.pitch_inertia: [34237, 17118]
    label: [a, b, c]
