#!/usr/bin/env bash
# Deliberately replace the committed regression baselines (tests/regression/baselines/) with the
# output of this build, recording why in tests/regression/CHANGELOG.md. Review the differences
# that `ccflutter compare` prints first; commit the baselines and the log together.
# Usage: scripts/update_regression_baselines.sh "why the results changed" [STUDY_NAME ...]
set -euo pipefail
if [ $# -lt 1 ] || [ -z "$1" ]; then
  echo "usage: $0 \"reason for the change\" [reg_study ...]" >&2
  exit 2
fi
reason=$1
shift
cd "$(dirname "$0")/.."
ccflutter=build/ccflutter
[ -x "$ccflutter" ] || { echo "build first: make build" >&2; exit 2; }
studies=("$@")
if [ ${#studies[@]} -eq 0 ]; then
  for f in tests/regression/studies/*.yaml; do studies+=("$(basename "$f" .yaml)"); done
fi
mkdir -p tests/regression/baselines
for name in "${studies[@]}"; do
  out=tests/regression/baselines/$name.h5
  if [ -f "$out" ]; then
    "$ccflutter" run "tests/regression/studies/$name.yaml" -q --no-cache -o "/tmp/$name.new.h5"
    "$ccflutter" compare "/tmp/$name.new.h5" "$out" --rtol 1e-5 --atol 1e-7 || true
    mv "/tmp/$name.new.h5" "$out"
  else
    "$ccflutter" run "tests/regression/studies/$name.yaml" -q --no-cache -o "$out"
  fi
  echo "updated $out"
done
{
  echo "## $(date -u +%Y-%m-%dT%H:%M:%SZ) $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo
  echo "Studies: ${studies[*]}"
  echo
  echo "Reason: $reason"
  echo
} >> tests/regression/CHANGELOG.md
echo "recorded in tests/regression/CHANGELOG.md; commit the baselines and the log together"
