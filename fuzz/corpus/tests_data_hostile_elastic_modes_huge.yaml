# expect: 3:27: analysis.elastic_modes: must be between 1 and 100 (retained elastic modes), got 99999999999999999999
base: ../../../configs/baseline.yaml
analysis: {elastic_modes: 99999999999999999999}
