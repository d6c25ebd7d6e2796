#!/usr/bin/env bash
# Test of scripts/make_report.py and scripts/claims.yaml (tests/scripts/test_make_report.py): every
# verdict of every claim forced from synthetic result files, each numeric threshold pinned by a
# scenario on either side of it, reasons, flags, failed cases and missing files; and the report's
# reader against a real result file of the C++ writer.
# Usage: tests/scripts/test_make_report.sh CCFLUTTER REAL_RESULT.h5
# Environment: PYTHON (default /usr/bin/python3), CLAIMS (default scripts/claims.yaml).
set -u
if [[ $# -ne 2 ]]; then
  echo "usage: $0 CCFLUTTER REAL_RESULT.h5" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
exec "${PYTHON:-/usr/bin/python3}" "$here/test_make_report.py" "$1" "$2"
