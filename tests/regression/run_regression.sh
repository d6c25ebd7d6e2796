#!/usr/bin/env bash
# CI regression of study outputs: rerun every reduced paper study in tests/regression/studies/
# and compare it with its committed baseline in tests/regression/baselines/ by physical
# quantity (crossings, least damping, damping and frequency curves) with `ccflutter compare`.
# Tolerances: rtol 1e-5, atol 1e-7 (a refined crossing is converged to 1e-6 relative; these
# leave room for last-bit differences between CPUs, never for a changed result).
# Usage: run_regression.sh CCFLUTTER [SOURCE_DIR]
set -euo pipefail
ccflutter=$1
src=${2:-$(cd "$(dirname "$0")/../.." && pwd)}
rtol=1e-5
atol=1e-7
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
status=0
for study in tests/regression/studies/*.yaml; do
  name=$(basename "$study" .yaml)
  baseline=tests/regression/baselines/$name.h5
  if [ ! -f "$baseline" ]; then
    echo "regression: no baseline for $name (scripts/update_regression_baselines.sh creates it)" >&2
    status=1
    continue
  fi
  "$ccflutter" run "$study" -q --no-cache -o "$work/$name.h5"
  if "$ccflutter" compare "$work/$name.h5" "$baseline" --rtol $rtol --atol $atol > "$work/$name.txt"; then
    echo "regression: $name equal within rtol=$rtol, atol=$atol"
  else
    echo "regression: $name DIFFERS from its baseline:" >&2
    cat "$work/$name.txt" >&2
    status=1
  fi
done
exit $status
