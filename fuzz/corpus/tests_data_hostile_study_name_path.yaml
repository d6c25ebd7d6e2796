# expect: 3:8: study: '../../../x' must be a name, not a path
# A study name that would put its result and manifest outside results/ and the cache.
study: ../../../x
base: ../../../configs/baseline.yaml
