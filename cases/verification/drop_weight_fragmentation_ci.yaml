# Drop weight test (fragmentation), CI size (tests/verification): as drop_weight_ci.yaml, with the
# broken particles cut into fragments (and re-broken as the weight keeps pushing) until the weight
# is stopped. t4 and t2 of the broken particles' progeny (fragments plus tracked fines, percent
# passing d/n of each original's size) against the UFRJ form (3.23), (3.25), (3.26), within 25%.
#     oredem run cases/verification/drop_weight_fragmentation_ci.yaml
# The full-size version (nine energies, x_min 0.25 mm) is drop_weight_fragmentation.yaml.
#
# What makes it fit CI (a few minutes on 2 cores, against about 25 for the full nine energies):
# - only the energies at and above E50 (P0 >= 0.5 at 5.5 mm is E >= about 560 J/kg): the spec
#   bars t4 and t2 there; below E50 it reports them (the full-size case has them);
# - x_min = 0.55 mm (d/10, as the single impacts) instead of 0.25 mm: t4 and t2 are measured at
#   d/4 = 1.4 mm and d/2 = 2.75 mm, so every cell below x_min passes both sieves whether it stays
#   in the DEM or leaves as tracked fines; it cuts the run about 20-fold (fewer, larger fragments
#   and a 2.2 times longer timestep). What it changes is mechanical only: fines below 0.55 mm no
#   longer carry load between the weight and the larger fragments (cases/verification/RESULTS.md
#   compares the two minimum sizes on the same originals).
materials_file: ../materials.yaml
verification:
  type: drop_weight_fragmentation
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [750, 1000, 1500, 2000, 3000 J/kg]
  particles_per_energy: 96
  seed: 13
  min_size: 0.55 mm               # x_min = d / 10: smaller cells become tracked fines
  plate_material: steel
  weight_mass_ratio: 50
  gap: 0.05
