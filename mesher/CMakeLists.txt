add_subdirectory(core)        # Eigen only
add_subdirectory(gmsh)        # the only code that includes gmsh.h
add_subdirectory(cases)       # the built-in reference cases (geometry + analytic metric)
add_subdirectory(background)  # metric-conforming triangles per patch, curves, parity
add_subdirectory(smt)         # systemic merging technique + global post-processing
