# The systemic merging technique and its global post-processing: aniquad::core only.
aniquad_library(NAME smt
  SOURCES cavity.cpp convert.cpp fallback.cpp former.cpp front.cpp local_ops.cpp optimize.cpp pole_fan.cpp post.cpp smoothing.cpp
          surface_untangle.cpp untangle.cpp valence.cpp
  DEPS aniquad::core)
