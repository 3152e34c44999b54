# Breakage in a general run: 64 copper-ore particles (spec shape #1, 10 mm, the spec's ore at
# Y = 5e8 Pa) thrown at 25 m/s (312 J/kg) onto a steel plate. About half of them break: each is cut
# into Laguerre-Voronoi fragments that follow the ore's primary progeny, the fragments keep the
# parent's motion and break again while the energy left in their contacts reaches their own
# fracture energies, and cells below minimum_size leave as tracked fines.
#
#     oredem run cases/examples/impact_breakage.yaml          # ~1 min on 2 cores
#
# Look at: series.csv (particles, breakage_events, fines_mass_kg; particle_mass_kg + fines_mass_kg
# stays the initial mass), size_distribution.csv / .png (the product, fines included), and the
# frames in ParaView (particles.xmf: colour by particle_size_m).

materials_file: ../materials.yaml    # copper_ore and steel of the spec, with every pair

settings:
  duration: 1.5 ms
  output_interval: 0.1 ms
  timestep: auto              # shortens itself as fragments appear
  gravity: [0, 0, -9.81 m/s2]
  seed: 11                    # fracture energies, fragments and orientations follow it
  minimum_size: 1 mm          # x_min: fragment cells below 1 mm become tracked fines

shapes:
  ore: { type: generated, preset: 1, seed: 7 }

walls:
  plate:
    material: steel
    mesh: { type: plane, centre: [0, 0, 0], normal: [0, 0, 1], size: [200 mm, 200 mm] }

particles:
  - type: lattice
    shape: ore
    material: copper_ore
    size: 10 mm
    origin: [-70 mm, -70 mm, 8 mm]   # the first site; 8 x 8 sites, 20 mm apart
    columns: [8, 8]
    count: 64
    spacing: 20 mm
    velocity: [0, 0, -25 m/s]
    random_orientation: true
