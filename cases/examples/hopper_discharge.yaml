# Hopper discharge: a flat-bottomed cylindrical hopper with a round orifice of D = 70 mm,
# 7 times the particles' sieve size d = 10 mm (spheres), filled by an inlet,
# settled, then opened at t = 1.0 s (the plug wall is switched off). Its discharge rate is
# compared with Beverloo's law W = C rho_b sqrt(g) (D - k d)^(5/2) by
# cases/examples/hopper/hopper.py (which wrote this file: `hopper.py case --shape sphere --ratio 7`).
#
#     oredem run cases/examples/hopper_discharge.yaml     # results in out/hopper_discharge/
#
# In ParaView: particles.xmf coloured by particle_speed_m_per_s, walls.xmf (the plug vanishes
# at t_open). series.csv: outlet_orifice_rate_t_per_h is the discharge rate per output interval,
# mass_balance_residual the ledger (0 to round-off); discharge.csv lists every particle that left.
# The materials are soft (E = 5 MPa) so that the run takes minutes: Beverloo's rate depends on
# geometry and friction, not on stiffness, while the overlaps stay near 1 % of d.
materials:
  grain:
    density: 2500 kg/m3
    young_modulus: 5e6 Pa
    breakage: unbreakable
  steel:
    density: 7800 kg/m3
    young_modulus: 5e6 Pa
    breakage: unbreakable
pairs:
  - { materials: [grain, grain], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [grain, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }

settings:
  duration: 1.70 s
  output_interval: 0.02 s
  seed: 11

shapes:
  grain: { type: sphere }

walls:
  mantle:                 # the hopper's side, open at both ends, normals inward
    material: steel
    mesh: { type: cylinder, radius: 87.500 mm, height: 295.000 mm, base: [0, 0, 0], segments: 64 }
  floor:                  # flat bottom with the orifice
    material: steel
    mesh: { type: annulus, centre: [0, 0, 0], normal: [0, 0, 1], inner_radius: 35.000 mm, outer_radius: 87.500 mm, segments: 64 }
  plug:                   # closes the orifice until t_open
    material: steel
    mesh: { type: disc, centre: [0, 0, 0], normal: [0, 0, 1], radius: 35.000 mm, segments: 64 }
    off_time: 1.0 s

inlets:
  fill:
    area: { disc: { centre: [0, 0, 290.000 mm], normal: [0, 0, -1], radius: 81.500 mm } }
    mass_rate: 40 kg/s     # more than the inlet can place: it feeds as fast as there is room
    total_mass: 6.3139 kg
    sizes: { classes: [[9.000 mm, 11.000 mm, 1]] }
    shape: grain
    material: grain
    velocity: [0, 0, -1 m/s]
    velocity_spread: 0.1 m/s

outlets:
  orifice:                # everything that falls 3 d below the floor
    half_space: { point: [0, 0, -30 mm], normal: [0, 0, -1] }
