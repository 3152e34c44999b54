# Drop weight test (fragmentation), CI size (tests/verification): as drop_weight_ci.yaml, with the
# broken particles cut into fragments (and re-broken as the weight keeps pushing) until the weight
# is stopped. t4 and t2 of the broken particles' progeny (fragments plus tracked fines, percent
# passing d/n of each original's size) against the UFRJ form (3.23), (3.25), (3.26), within 25%.
#     oredem run cases/verification/drop_weight_fragmentation_ci.yaml
# The full-size version (nine energies, x_min 0.25 mm) is drop_weight_fragmentation.yaml.
#
# What makes it fit CI (about a minute on 2 cores, against about 25 for the full nine energies at
# 96 per energy) and what it can see:
# - one energy above E50 (P0 >= 0.5 at 5.5 mm is E >= about 560 J/kg; here P0 = 0.65), where the
#   spec bars t4 and t2, with 288 particles. The higher energies are barred at full size only
#   (drop_weight_fragmentation.yaml, scripts/verify): there the DEM's t4 lies above the model by
#   a margin that grows with energy (re-breakage; cases/verification/studies/PROGENY_HIGH_ENERGY.md),
#   more at this case's x_min than at 0.25 mm, too close to the bar for a CI sample to tell a
#   defect from chance.
# - x_min = 0.55 mm (d/10, as the single impacts) instead of 0.25 mm: a 20-fold shorter run
#   (fewer, larger fragments, a 2.2 times longer timestep). The progeny a cut asks for does not
#   depend on x_min (it is truncated at r_b d), and t4 and t2 are measured at d/4 = 1.4 mm and
#   d/2 = 2.75 mm, so cells below x_min pass both sieves whether they stay or leave as tracked
#   fines. What x_min changes is mechanical: fines that leave no longer carry load between the
#   weight and the larger fragments, which then break more. At 750 J/kg, where a broken particle
#   breaks about once, that is small; at 3000 J/kg it adds a few points of t4 (the study above).
materials_file: ../materials.yaml
verification:
  type: drop_weight_fragmentation
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [750 J/kg]
  particles_per_energy: 288
  seed: 13
  min_size: 0.55 mm               # x_min = d / 10: smaller cells become tracked fines
  plate_material: steel
  weight_mass_ratio: 50
  gap: 0.05
