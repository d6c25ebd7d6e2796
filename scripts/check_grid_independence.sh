#!/usr/bin/env bash
# Acceptance of issue 13 on every study in studies/: for each case, the crossings (kind, mode,
# airspeed to 1e-6 relative) and the least damping per mode (to 1e-6) on 6 output airspeeds equal
# those on 1000 output airspeeds over the same range. The same check on the reduced regression
# studies runs in make test (tests/stability/test_grid_independence.cpp); this one takes about a
# minute. Usage: scripts/check_grid_independence.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
exec "$build/test_stability" "[.acceptance_studies]"
