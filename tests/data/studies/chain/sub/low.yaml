base: ../../../../../configs/baseline.yaml
wing: {elements: 6, airfoil: {file: ../../../../../configs/airfoils/cc17_representative.yaml}}
analysis: {elastic_modes: 2}
