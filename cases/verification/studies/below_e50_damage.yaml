# Study (issue 21 item 6, BELOW_E50.md): the fragmentation drop weight at all nine energies of the
# full-size case, at the CI case's reduced size (x_min 0.55 mm = d/10, 96 per energy), with the
# fragment rule `fragment_inheritance: damage` (see below_e50_none.yaml for today's: fragments draw fresh fracture energies and
# their contacts start from zero force). The _damage and _stored_energy files differ only in that key.
# Not run by scripts/verify or the tests (they read cases/verification/*.yaml only).
#     OMP_NUM_THREADS=1 oredem run cases/verification/studies/below_e50_damage.yaml --out out/e50/damage
materials_file: ../../materials.yaml
verification:
  type: drop_weight_fragmentation
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [150, 250, 400, 550, 750, 1000, 1500, 2000, 3000 J/kg]
  particles_per_energy: 96
  seed: 13
  min_size: 0.55 mm
  plate_material: steel
  weight_mass_ratio: 50
  gap: 0.05
  fragment_inheritance: damage
