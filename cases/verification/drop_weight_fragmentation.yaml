# Drop weight test (fragmentation), full size: as drop_weight.yaml, at nine
# energies, with the broken particles cut into fragments (and re-broken as the weight keeps
# pushing) until the weight is stopped. t10, t4 and t2 of the broken particles' progeny (fragments
# plus tracked fines, percent passing d/n of each original's size) against the UFRJ form (3.23),
# (3.25), (3.26).
#     oredem run cases/verification/drop_weight_fragmentation.yaml
# The CI version (96 per energy) is drop_weight_fragmentation_ci.yaml.
materials_file: ../materials.yaml
verification:
  type: drop_weight_fragmentation
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [150, 250, 400, 550, 750, 1000, 1500, 2000, 3000 J/kg]
  particles_per_energy: 288
  stations_per_run: 96            # each energy in three simulations of 96 stations (the default)
  seed: 13
  min_size: 0.25 mm               # x_min about d / 22: smaller cells become tracked fines
  plate_material: steel
  weight_mass_ratio: 50
  gap: 0.05
