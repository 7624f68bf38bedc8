# Tests of adapt/ (error estimator, metric) and fe_bridge/solver (reference FE solver).
aniquad_test(NAME adapt_tests
             SOURCES test_hessian.cpp test_metric.cpp test_gradation.cpp test_mesh_metric_field.cpp
                     test_adapt_errors.cpp test_build_metric.cpp test_curvature_metric.cpp random_mesh.cpp
             DEPS aniquad::adapt aniquad::fe_solver)
aniquad_test(NAME fe_solver_tests SOURCES test_poisson.cpp random_mesh.cpp DEPS aniquad::fe_solver)
