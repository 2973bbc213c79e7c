obscura_test(study_tests study/convergence_test.cpp study/sampler_study_test.cpp)
