list(APPEND OBSCURA_SOURCES
  src/bake/atlas_charts.cpp
  src/bake/atlas_packing.cpp
  src/bake/atlas_raster.cpp
  src/bake/bake_checkpoint.cpp
  src/bake/bake_elements.cpp
  src/bake/bake_job.cpp
  src/bake/bake_preview.cpp
  src/bake/bake_settings.cpp
  src/bake/baked_mesh.cpp
  src/bake/baker.cpp
  src/bake/export_csv.cpp
  src/bake/export_glb.cpp
  src/bake/export_ply.cpp
  src/bake/lightmap_atlas.cpp
  src/bake/lightmap_fill.cpp
  src/bake/lightmap_image.cpp
)
