# Case files in, results out.
oredem_module(oredem_io io oredem_core oredem_breakage yaml-cpp)
