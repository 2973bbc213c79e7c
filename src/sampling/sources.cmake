list(APPEND OBSCURA_SOURCES
  src/sampling/cosine_directions.cpp
  src/sampling/distribution.cpp
  src/sampling/halton_sampler.cpp
  src/sampling/permutation.cpp
  src/sampling/radical_inverse.cpp
  src/sampling/r2_sampler.cpp
  src/sampling/random_sampler.cpp
  src/sampling/sampler.cpp
  src/sampling/sobol_sampler.cpp
  src/sampling/stratified_sampler.cpp
  src/sampling/systematic_sampler.cpp
  src/sampling/warp.cpp
)
