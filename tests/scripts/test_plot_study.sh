#!/usr/bin/env bash
# Test of scripts/plot_study.py on one result file.
# Usage: tests/scripts/test_plot_study.sh RESULT.h5
# Runs the script (with --root-locus) into a temporary folder and checks that it exits 0, that
# <study>_damping.png, <study>_frequency.png and one locus per plottable case are written as
# non-empty PNG files, that every file it lists exists, and that an unreadable input exits 2
# with a message naming the file. Environment: PYTHON (default /usr/bin/python3).
set -u

if [[ $# -ne 1 ]]; then
  echo "usage: $0 RESULT.h5" >&2
  exit 2
fi
result=$1
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
script="$here/../../scripts/plot_study.py"
python=${PYTHON:-/usr/bin/python3}

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

[[ -f "$result" ]] || { echo "FAIL: no result file '$result'" >&2; exit 1; }
[[ -f "$script" ]] || { echo "FAIL: no script '$script'" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/test_plot_study.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# The study name and the number of cases that can be plotted, read the way the script reads them.
read -r study n_ok < <("$python" - "$result" <<'EOF'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    name = f.attrs.get("study_name", "")
    name = name.decode() if isinstance(name, bytes) else str(name)
    ok = 0
    for g in f["cases"].values():
        status = g.attrs.get("status", "ok")
        status = status.decode() if isinstance(status, bytes) else str(status)
        if status != "failed" and g["velocity"].shape[0] > 0 and g["mode_label"].shape[0] > 0:
            ok += 1
    print(name, ok)
EOF
)
if [[ -z "${study:-}" ]]; then
  echo "FAIL: cannot read the study name of '$result'" >&2
  exit 1
fi

# 1. A normal run.
out="$tmp/plots"
"$python" "$script" "$result" -o "$out" --root-locus --dpi 60 >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
if [[ $rc -ne 0 ]]; then
  fail "plot_study.py exited $rc on '$result'"
  cat "$tmp/stdout" "$tmp/stderr" >&2
fi

is_png() {  # non-empty with the PNG signature
  [[ -s "$1" ]] && [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == "89504e470d0a1a0a" ]]
}

if [[ $n_ok -gt 0 ]]; then
  safe=$(printf '%s' "$study" | sed -E 's/[^A-Za-z0-9._+-]+/_/g; s/^_+//; s/_+$//')
  for kind in damping frequency; do
    f="$out/${safe}_${kind}.png"
    is_png "$f" || fail "missing or empty PNG: $f"
  done
  n_locus=$(find "$out" -name "${safe}_*_locus.png" -size +0 | wc -l)
  [[ $n_locus -eq $n_ok ]] || fail "expected $n_ok locus PNGs, found $n_locus"
fi

# Every file the script reports as written exists and is a PNG; the count matches.
listed=0
while IFS= read -r line; do
  f=${line#  }
  listed=$((listed + 1))
  is_png "$f" || fail "listed file is not a non-empty PNG: $f"
done < <(grep -E '^  .*\.png$' "$tmp/stdout")
on_disk=$(find "$out" -name '*.png' | wc -l)
[[ $listed -eq $on_disk ]] || fail "script lists $listed PNGs, $on_disk on disk"
[[ $n_ok -eq 0 || $listed -ge 2 ]] || fail "fewer than 2 PNGs written"

# 2. An unreadable input: exit 2, the message names the file.
bad="$tmp/not_a_result.h5"
echo "not HDF5" >"$bad"
"$python" "$script" "$bad" -o "$tmp/bad_plots" >"$tmp/bad_stdout" 2>"$tmp/bad_stderr"
rc=$?
[[ $rc -eq 2 ]] || fail "unreadable input: expected exit 2, got $rc"
grep -q "not_a_result.h5" "$tmp/bad_stderr" || fail "unreadable input: message does not name the file"

if [[ $failures -ne 0 ]]; then
  echo "test_plot_study: $failures failure(s) for '$result'" >&2
  exit 1
fi
echo "test_plot_study: OK ($listed PNGs for study '$study')"
exit 0
