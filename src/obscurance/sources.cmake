list(APPEND OBSCURA_SOURCES
  src/obscurance/ambient.cpp
  src/obscurance/estimator.cpp
  src/obscurance/falloff.cpp
)
