# The code that turns the cases into scenes: cases/scene (a Simulation from a case file, and the
# per-particle draws every scene builder shares) and cases/verification/driver (the breakage
# verification cases: their reader, scenes, runs, analytical comparison and output). Used by the
# oredem program and the tests.
oredem_module(oredem_scene cases/scene oredem_io oredem_engine oredem_kernels oredem_breakage oredem_core)
oredem_module(oredem_verification cases/verification/driver oredem_scene oredem_io oredem_engine oredem_kernels oredem_breakage
              oredem_core)
