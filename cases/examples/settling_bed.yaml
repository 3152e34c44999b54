# A first oredem case: 200 copper-ore particles (spec shape #1, 8 mm) dropped on a
# lattice into a steel box, where they settle into a bed. Runs in well under a minute on 2 cores:
#
#     oredem run cases/examples/settling_bed.yaml            # results in out/settling_bed/
#
# Then open out/settling_bed/particles.xmf in ParaView (XDMF Reader), colour by
# face_speed_m_per_s, and plot series.csv (the kinetic energy falls to ~0 as the bed settles).
# The schema is documented at the top of io/CaseFile.hpp. Quantities carry their units; a bare
# number inside a vector takes the unit written last in it ([0, 0, -9.81 m/s2]).

# Materials, embedded in the format of cases/materials.yaml (io/MaterialsFile.hpp). A case may
# instead name a materials file: `materials_file: ../materials.yaml` (relative to this file).
# The ore is the spec's copper ore except for its Young's modulus: 2e7 Pa instead of 5e8 Pa. The
# timestep follows sqrt(m / k), so a 25x softer ore takes 5x fewer steps, which lets this example
# run in seconds; use the shipped value for real work.
materials:
  copper_ore:
    density: 2930 kg/m3
    young_modulus: 2e7 Pa         # softened for speed (spec: 5e8 Pa)
    breakage:
      model: tavares
      e_inf: 213.5 J/kg
      d0: 8.073 mm
      phi: 1.219
      sigma: 0.799
      e_max: none
      gamma: 5.0
      A: 67.7 %
      b_prime: 0.029
      tn:
        t1.2: [0.51, 11.95]
        t1.5: [1.07, 13.87]
        t2: [1.01, 8.09]
        t4: [1.08, 3.03]
        t25: [1.01, 0.53]
        t50: [1.03, 0.36]
        t75: [1.03, 0.30]
  steel:
    density: 7800 kg/m3
    young_modulus: 5e9 Pa         # the bed cases' value
    breakage: unbreakable
pairs:                            # contact parameters of every pair (spec table)
  - { materials: [copper_ore, copper_ore], static_friction: 0.8, dynamic_friction: 0.8, restitution: 0.3 }
  - { materials: [copper_ore, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }

settings:
  duration: 0.2 s           # simulated time
  output_interval: 0.01 s   # one ParaView frame and one series.csv row every 10 ms
  timestep: auto            # the Loading N-Steps rule (15 steps per contact's loading time)
  gravity: [0, 0, -9.81 m/s2]
  seed: 42                  # orientations (and sizes / shape mixes where drawn) follow from it,
                            # and so do fracture energies and fragments
  minimum_size: 0.8 mm      # minimum global size x_min (required when the ore breaks): smaller
                            # particles never break; smaller fragment cells become tracked fines

shapes:
  ore:                      # a name used by the particle generators below
    type: generated
    preset: 1               # spec shape #1: vertical AR 0.8, horizontal AR 1.0, 25 corners, degree 3
    seed: 7                 # which of the many shape-#1 polyhedra (all particles share it)

walls:
  box:                      # a closed box with its normals inward, so the particles stay inside
    material: steel
    mesh:
      type: box
      centre: [0, 0, 40 mm]
      size: [80 mm, 80 mm, 80 mm]   # 80 x 80 mm floor, lid 80 mm up

particles:
  - type: lattice           # particles on a cubic lattice that never starts overlapping
    shape: ore
    material: copper_ore
    size: 8 mm              # square-hole sieve size; the shape is scaled to it
    region:                 # the lattice fills this box (pitch 1.05 x the bounding diameter)...
      box: { min: [-38, -38, 2 mm], max: [38, 38, 78 mm] }
    count: 200              # ...up to 200 particles, bottom layer first
    velocity: [0, 0, -0.2 m/s]
    random_orientation: true
