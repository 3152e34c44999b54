#!/bin/bash
# Study (PROGENY_HIGH_ENERGY.md): one reduced run, one thread, breakage log on.
#   run.sh CASE.yaml OUTDIR [ENV=VALUE ...]   (from the worktree root; binary build/apps/oredem)
case=$1; out=$2; shift 2
mkdir -p "$(dirname "$out")"
start=$(date +%s)
env OMP_NUM_THREADS=1 OREDEM_STUDY_BREAKAGE_LOG=1 "$@" build/apps/oredem run "$case" --out "$out" > "$out.log" 2>&1
rc=$?
echo "rc=$rc wall=$(( $(date +%s) - start )) s case=$case env=$*" | tee -a "$out.log"
