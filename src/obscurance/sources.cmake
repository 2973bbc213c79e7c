list(APPEND OBSCURA_SOURCES
  src/obscurance/adaptive_estimator.cpp
  src/obscurance/ambient.cpp
  src/obscurance/estimator.cpp
  src/obscurance/falloff.cpp
  src/obscurance/inner_obscurance.cpp
  src/obscurance/nondiffuse.cpp
  src/obscurance/sparse_grid.cpp
)
