obscura_test(obscurance_tests obscurance/estimator_test.cpp obscurance/ambient_test.cpp obscurance/nondiffuse_test.cpp
             obscurance/adaptive_test.cpp obscurance/estimate_many_test.cpp obscurance/sparse_grid_test.cpp)
