# Drop weight test (breakage probability), CI size (tests/verification): a flat-ended steel
# prism (24 sides, a rigid body 100x heavier than the mean particle, guided: it neither turns nor
# moves sideways, as in a tester; `weight: free` lets it) falls on a particle of
# 5.5 mm copper ore (4.75-6.30 mm, shape #1) resting on a stable face on a steel anvil (the face it
# tips onto from a random orientation; `orientation: random` balances it on a vertex), E = M g h / m for each
# particle; the weight starts just above the particle at sqrt(2 g h). 96 particles per energy,
# compared with P0(E) of the Tavares model. ledger.csv: where each weight's energy went.
#     oredem run cases/verification/drop_weight_ci.yaml    # -> out/drop_weight_ci/verification.csv
# The full-size version is drop_weight.yaml; fragmentation: drop_weight_fragmentation*.yaml.
materials_file: ../materials.yaml
verification:
  type: drop_weight
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [200, 350, 550, 850, 1500 J/kg]
  particles_per_energy: 96
  seed: 12
  min_size: 0.25 mm               # x_min about d / 22
  plate_material: steel           # anvil and weight
  weight_mass_ratio: 100
  gap: 0.05
