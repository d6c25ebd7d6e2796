#!/usr/bin/env bash
# Browser tests of the study explorer (scripts/explore.py) in headless Debian Chromium, driven by
# playwright-core (tests/browser/explorer.test.mjs, node's test runner).
#
# Usage: run_browser_tests.sh CCFLUTTER SOURCE_DIR WORK_DIR [--paper]
#   default   run the reduced studies (tests/regression/studies/*.yaml and tests/browser/studies/)
#             with CCFLUTTER into WORK_DIR/results, write their pages, test every page
#   --paper   test the pages of the paper's result files SOURCE_DIR/results/*.h5 instead (written
#             into WORK_DIR, results/ is not touched); exit 77 (skipped) when there are none
# Screenshots of every page: WORK_DIR/screenshots/<study>.png. Needs `make deps` (chromium and the
# npm packages in node_modules/); says so when they are missing.
set -uo pipefail

if [[ $# -lt 3 ]]; then
  echo "usage: $0 CCFLUTTER SOURCE_DIR WORK_DIR [--paper]" >&2
  exit 2
fi
ccflutter=$1
src=$(cd "$2" && pwd)
work=$3
mode=${4:-reduced}
python=${PYTHON:-/usr/bin/python3}
export CHROMIUM=${CHROMIUM:-/usr/bin/chromium}

for need in "$src/node_modules/playwright-core/package.json" \
            "$src/node_modules/uplot/package.json"; do
  if [[ ! -f "$need" ]]; then
    echo "FAIL: $need is missing: run 'make deps' (npm ci from package-lock.json)" >&2
    exit 1
  fi
done
if [[ ! -x "$CHROMIUM" ]]; then
  echo "FAIL: no Chromium at $CHROMIUM: run 'make deps' (Debian package chromium)" >&2
  exit 1
fi

rm -rf "$work"
mkdir -p "$work/results" "$work/pages"
if [[ "$mode" == "--paper" ]]; then
  shopt -s nullglob
  results=("$src"/results/*.h5)
  if [[ ${#results[@]} -eq 0 ]]; then
    echo "SKIP: no paper result files in $src/results (run 'make paper' first)"
    exit 77
  fi
else
  studies=("$src"/tests/regression/studies/*.yaml "$src"/tests/browser/studies/*.yaml)
  results=()
  for study in "${studies[@]}"; do
    out="$work/results/$(basename "$study" .yaml).h5"
    "$ccflutter" run "$study" -q --no-cache -o "$out"
    rc=$?
    if [[ $rc -ne 0 ]]; then
      echo "FAIL: ccflutter run $study exited $rc" >&2
      exit 1
    fi
    results+=("$out")
  done
  # The hooks (mode shapes, sensitivities) on a fixture: the datasets no result file holds yet.
  "$python" "$src/tests/browser/make_hook_fixture.py" "${results[0]}" "$work/results/hooks_fixture.h5" || {
    echo "FAIL: tests/browser/make_hook_fixture.py" >&2
    exit 1
  }
  results+=("$work/results/hooks_fixture.h5")
fi

"$python" "$src/scripts/explore.py" "${results[@]}" -d "$work/pages" || {
  echo "FAIL: scripts/explore.py could not write the pages" >&2
  exit 1
}
"$python" "$src/tests/browser/expected.py" "$work/expected.json" "${results[@]}" || {
  echo "FAIL: tests/browser/expected.py could not read the result files" >&2
  exit 1
}
cd "$src"
# FRESH: the result files were written here by this build (not results/ of an older make paper),
# so they must hold everything this build writes (the crossing modes).
fresh=1
[[ "$mode" == "--paper" ]] && fresh=0
FRESH=$fresh PAGES="$work/pages" EXPECTED="$work/expected.json" SHOTS="$work/screenshots" \
  node --test --test-reporter=spec tests/browser/explorer.test.mjs
rc=$?
echo "browser tests: pages in $work/pages, screenshots in $work/screenshots"
exit $rc
