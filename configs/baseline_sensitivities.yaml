# Worked example of docs/SENSITIVITIES.md (issue 16): the baseline aircraft with high blowing and
# the sensitivities of every event to six design parameters. Which of them moves the 1B flutter
# recovery speed and the structural damping the 1B mode needs most?
#   ccflutter run configs/baseline_sensitivities.yaml -o results/baseline_sensitivities.h5
#   ccflutter summary results/baseline_sensitivities.h5
#   /usr/bin/python3 scripts/plot_sensitivities.py results/baseline_sensitivities.h5
base: [baseline.yaml, high_blowing.yaml]
description: baseline aircraft, high blowing, sensitivities to six design parameters
analysis:
  sensitivities: [wing.EI, wing.GJ, fuselage.pitch_inertia, wing.root_offset, wing.sweep,
                  wing.blowing.cmu_mach2]
