list(APPEND OBSCURA_SOURCES
  src/render/ambient_field.cpp
  src/render/ambient_term.cpp
  src/render/ao_integrator.cpp
  src/render/integrator.cpp
  src/render/light_set.cpp
  src/render/light_shooting.cpp
  src/render/obscurance_integrator.cpp
  src/render/path_reuse.cpp
  src/render/path_tracer.cpp
  src/render/primary_hits.cpp
  src/render/render_job.cpp
  src/render/reprojection.cpp
  src/render/settings.cpp
  src/render/pixel_obscurance_cache.cpp
  src/render/sparse_obscurance.cpp
)
