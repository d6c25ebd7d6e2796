study: equivalent_written_differently
base: ../../../configs/baseline.yaml
set: {analysis: {elastic_modes: 2.0}, wing: {elements: 6.0}}
sweep: [{product: {wing.sweep: [0.0, 3e+1], wing.structural_damping: [0.0, 2.0e-2]}}]
