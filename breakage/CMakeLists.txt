# The Tavares and Ab-t10 models as host/device functions (headers), and later the host fragmenter.
oredem_module(oredem_breakage breakage oredem_core)
add_subdirectory(fragmenter)
