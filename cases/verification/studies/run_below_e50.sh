#!/bin/sh
# The BELOW_E50.md study, each energy on its own: one case per (rule, energy), so that every rule
# breaks the same originals. (In one nine-energy case the originals of each later energy get ids
# after the fragments of the energies run before them, and with the ids their fracture energies:
# a rule that makes a different number of fragments changes the later energies' originals.)
#     cases/verification/studies/run_below_e50.sh [OREDEM] [OUT]    # default build/apps/oredem out/e50/per_energy
# Runs two at a time, one thread each; then below_e50_table.py OUT.
set -eu
exe=${1:-build/apps/oredem}
out=${2:-out/e50/per_energy}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/cases"
jobs=""
for e in 3000 2000 1500 1000 750 550 400 250 150; do
  for rule in none damage stored_energy; do
    sed "s|^materials_file: .*|materials_file: $here/../../materials.yaml|; s|^  energies: .*|  energies: [$e J/kg]|; s|^  fragment_inheritance: .*||" \
      "$here/below_e50_none.yaml" > "$out/cases/${rule}_$e.yaml"
    echo "  fragment_inheritance: $rule" >> "$out/cases/${rule}_$e.yaml"
    jobs="$jobs ${rule}_$e"
  done
done
export OMP_NUM_THREADS=1 OMP_PROC_BIND=false
printf '%s\n' $jobs | xargs -P 2 -I{} sh -c "/usr/bin/time -f '{} wall %e s' '$exe' run '$out/cases/{}.yaml' --out '$out/{}' --quiet > '$out/{}.log' 2>&1"
