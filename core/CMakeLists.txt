# Types, units, materials, particles, shapes, geometry.
oredem_module(oredem_core core Kokkos::kokkos Eigen3::Eigen)
