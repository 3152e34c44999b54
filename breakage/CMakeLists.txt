# The Tavares and Ab-t10 models as host/device functions (headers) and CutParent.cpp, the host cut
# of one broken parent, which calls the host-only fragmenter (CGAL stays inside oredem_fragmenter:
# no CGAL header may be included by a file of this folder, which nvcc compiles in a CUDA build).
oredem_module(oredem_breakage breakage oredem_core oredem_fragmenter)
add_subdirectory(fragmenter)
