#!/usr/bin/env bash
# The MPI build (-DCCFLUTTER_MPI=ON; `make test-mpi`): `mpirun -np K ccflutter run` equals the
# threaded output (compare --rtol 0 --atol 0, h5diff without the root attributes created_utc and
# command_line), with -np 2 and 3, without and with the cache; a failing case gives exit code 1 and
# the same file; invalid input exit code 2; SIGTERM to rank 0 keeps the completed cases (130).
# Usage: test_mpi.sh CCFLUTTER MPIRUN   (from the source folder)
set -uo pipefail
ccflutter=${1:?usage: test_mpi.sh CCFLUTTER MPIRUN}
mpirun=${2:-mpirun}
# CI runs as root; Open MPI refuses that unless told. A 2-core machine runs 3 ranks: oversubscribe.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
mpi=("$mpirun" --oversubscribe)

dir=$(mktemp -d "${TMPDIR:-/tmp}/ccflutter_mpi_test.XXXXXX")
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

same() {  # same A B: bit-identical datasets, only created_utc/command_line may differ
  "$ccflutter" compare --rtol 0 --atol 0 "$1" "$2" >"$dir/compare.txt" 2>&1 ||
    { fail "compare $1 $2"; cat "$dir/compare.txt" >&2; }
  h5diff --exclude-path /provenance --exclude-attribute / "$1" "$2" >"$dir/h5diff.txt" 2>&1 ||
    { fail "h5diff $1 $2"; head -40 "$dir/h5diff.txt" >&2; }
}

run_mpi() {  # run_mpi NP EXPECTED_EXIT ARGS...: mpirun -np NP ccflutter ARGS
  local np=$1 want=$2
  shift 2
  local start=$SECONDS
  timeout -s KILL 300 "${mpi[@]}" -np "$np" "$ccflutter" "$@" >"$dir/out.txt" 2>"$dir/err.txt"
  local rc=$?
  echo "mpirun -np $np ccflutter $*: exit $rc in $((SECONDS - start)) s"
  if [ "$rc" -ne "$want" ]; then
    fail "mpirun -np $np ccflutter $*: exit $rc, expected $want"
    cat "$dir/err.txt" >&2
  fi
}

study=tests/data/studies/sweep24.yaml

# The threaded reference.
"$ccflutter" run "$study" -q --no-cache -j 2 -o "$dir/threads.h5" || fail "threaded run"

for np in 2 3; do
  run_mpi "$np" 0 run "$study" --no-cache -o "$dir/mpi$np.h5"
  same "$dir/mpi$np.h5" "$dir/threads.h5"
  grep -q "24 cases: 24 computed, 0 cached, 0 failed" "$dir/err.txt" || fail "-np $np: summary line"
  [ -z "$(find "$dir" -maxdepth 1 -name '.ccflutter-mpi-*')" ] || fail "-np $np: scratch folder left"
done

# Workers write the cache; rank 0 the manifest; a rerun computes nothing and gives the same file.
run_mpi 3 0 run "$study" --cache "$dir/cache" -j 2 -o "$dir/cached1.h5"
same "$dir/cached1.h5" "$dir/threads.h5"
[ "$(find "$dir/cache" -maxdepth 1 -name '*.h5' | wc -l)" -eq 24 ] || fail "24 cache entries"
[ "$(wc -l <"$dir/cache/manifests/sweep24.tsv")" -eq 24 ] || fail "24 ids in the manifest"
run_mpi 2 0 run "$study" --cache "$dir/cache" -o "$dir/cached2.h5"
grep -q "24 cases: 0 computed, 24 cached, 0 failed" "$dir/err.txt" || fail "cached rerun"
same "$dir/cached2.h5" "$dir/threads.h5"

# A failing case: exit code 1 from rank 0, the file as the threaded runner writes it.
"$ccflutter" run tests/data/runner/one_fails.yaml -q --no-cache -o "$dir/fails_threads.h5"
[ $? -eq 1 ] || fail "threaded one_fails: exit code"
run_mpi 3 1 run tests/data/runner/one_fails.yaml --no-cache -o "$dir/fails_mpi.h5"
same "$dir/fails_mpi.h5" "$dir/fails_threads.h5"
grep -q "below 0.05" "$dir/err.txt" || fail "the failed case's message on rank 0"

# Invalid input: exit code 2, the problems listed once (by rank 0 only).
run_mpi 3 2 run tests/data/studies/unknown_key.yaml -o "$dir/invalid.h5"
[ "$(grep -c "unknown study key" "$dir/err.txt")" -eq 2 ] || fail "invalid input listed once"

# SIGTERM to rank 0: stop handing out, wait for the running cases, complete=false, exit 130.
timeout -s KILL 300 "${mpi[@]}" -np 3 "$ccflutter" run tests/data/runner/slow.yaml -q \
  --cache "$dir/slow_cache" -o "$dir/slow.h5" >"$dir/out.txt" 2>"$dir/err.txt" &
launcher=$!
rank0=""
for _ in $(seq 300); do
  if [ -z "$rank0" ]; then
    # timeout -> mpirun -> ranks
    for m in $(pgrep -P "$launcher" 2>/dev/null); do
      for p in $(pgrep -P "$m" 2>/dev/null); do
        tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=0 && rank0=$p
      done
    done
  fi
  [ -n "$rank0" ] && [ "$(find "$dir/slow_cache" -maxdepth 1 -name '*.h5' 2>/dev/null | wc -l)" -ge 1 ] && break
  sleep 0.1
done
if [ -z "$rank0" ]; then
  fail "rank 0 of the slow run not found"
  kill "$launcher" 2>/dev/null
  wait "$launcher"
else
  kill -TERM "$rank0"
  wait "$launcher"
  rc=$?
  [ "$rc" -eq 130 ] || { fail "SIGTERM to rank 0: exit $rc, expected 130"; cat "$dir/err.txt" >&2; }
  h5dump -a /complete "$dir/slow.h5" 2>/dev/null | grep -q "(0): 0" || fail "interrupted file: complete=false"
  # cases in the file, and those of them that are ok (failed cases are never cached)
  read -r n ok < <("$ccflutter" summary --json "$dir/slow.h5" 2>/dev/null | /usr/bin/python3 -c '
import json, sys
cases = json.load(sys.stdin)["cases"]
print(len(cases), sum(c["status"] == "ok" for c in cases))')
  { [ "${n:-0}" -ge 1 ] && [ "${n:-0}" -lt 12 ]; } || fail "interrupted file holds ${n:-no} of 12 cases"
  "$ccflutter" run tests/data/runner/slow.yaml --dry-run --cache "$dir/slow_cache" >"$dir/dry.txt"
  grep -q "12 cases: $((12 - ${ok:-0})) to run, ${ok:-0} cached" "$dir/dry.txt" ||
    fail "rerun after SIGTERM: $(tail -1 "$dir/dry.txt"), ${ok:-0} ok cases kept"
fi

if [ "$failures" -ne 0 ]; then
  echo "test_mpi: $failures failure(s)" >&2
  exit 1
fi
echo "test_mpi: ok"
