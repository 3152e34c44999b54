# Device code that runs every step.
oredem_module(oredem_kernels kernels oredem_core oredem_breakage)
