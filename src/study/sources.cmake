list(APPEND OBSCURA_SOURCES
  src/study/charts.cpp
  src/study/sampler_study.cpp
)
