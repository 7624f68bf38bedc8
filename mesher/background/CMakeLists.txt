# Metric-conforming background triangles per patch: curves, parity, own remesher in (u,v).
aniquad_library(NAME background
  SOURCES surface_metric.cpp curves.cpp parity.cpp tri_store.cpp initial_tri.cpp remesh.cpp pole_fix.cpp background.cpp
  DEPS aniquad::core)
