#!/usr/bin/env bash
# Runs settled_bed_sphere.in with LIGGGHTS on 1 and on 2 MPI ranks and prints the timed runs'
# particle-steps per second, for comparison with
#   OMP_NUM_THREADS=2 OMP_PROC_BIND=false OREDEM_BENCH_STEPS=600 \
#     build/bench/oredem-bench --benchmark_filter='BM_SettledBed/sphere/10000/'
# LIGGGHTS is not a dependency of oredem; install it only for this comparison:
#   apt-get install liggghts openmpi-bin     (Debian 12: LIGGGHTS 3.8.0)
# Usage: bench/reference/liggghts/run.sh [ranks ...]   (default: 1 2)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
for tool in liggghts mpirun; do
  command -v "$tool" > /dev/null || { echo "run.sh: '$tool' not found (apt-get install liggghts openmpi-bin)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ranks=("$@")
[ ${#ranks[@]} -gt 0 ] || ranks=(1 2)
as_root=()
[ "$(id -u)" -ne 0 ] || as_root=(--allow-run-as-root)
for np in "${ranks[@]}"; do
  (cd "$work" && mpirun "${as_root[@]}" -np "$np" liggghts -log none -in "$here/settled_bed_sphere.in" > "log.$np" 2>&1) ||
    { echo "run.sh: LIGGGHTS failed on $np ranks; its log:" >&2; cat "$work/log.$np" >&2; exit 1; }
  # "Loop time of T on P procs for S steps with N atoms": the first run is the untimed settle.
  awk -v np="$np" '/^Loop time of/ { n++; if (n == 1) next; t += $4; s += $9; atoms = $12; runs++ }
    /^ +[0-9]+ +[0-9]+ +[-0-9.e]+ +[0-9]+ *$/ { contacts = $4 }
    END { if (runs == 0) { print "run.sh: no timed run in the log" > "/dev/stderr"; exit 1 }
          printf "LIGGGHTS %d rank(s): %d atoms, %d timed steps in %.3f s: %.3g particle-steps/s; contacts per particle at the end %.2f\n",
                 np, atoms, s, t, atoms * s / t, contacts / atoms }' "$work/log.$np"
done
