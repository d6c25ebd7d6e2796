# expect: 4:74: wing.blowing.spanwise_factor[1]: must be a number (factor on C_mu), got the text 'two'
# expect: 4:79: wing.blowing.spanwise_factor[2]: must be a number (factor on C_mu), got a list
base: ../../../configs/baseline.yaml
wing: {blowing: {schedule: constant_cmu, cmu: 0.01, spanwise_factor: [1, two, [3]]}}
