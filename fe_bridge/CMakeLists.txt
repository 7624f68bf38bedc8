add_subdirectory(solver)  # the small reference FE solver (Q1 / P1) used by the adaptive loop
