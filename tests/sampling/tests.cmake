obscura_test(sampling_tests
  sampling/chi2_test.cpp
  sampling/distribution_test.cpp
  sampling/hash_test.cpp
  sampling/integration_test.cpp
  sampling/sampler_test.cpp
  sampling/warp_chi2_test.cpp
)
