# expect: 3:8: study: '/etc/passwd' must be a name, not a path
# An absolute path as a study name (results/<name>.h5 and the manifest would leave their folders).
study: /etc/passwd
base: ../../../configs/baseline.yaml
