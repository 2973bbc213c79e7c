list(APPEND OBSCURA_SOURCES
  src/bake/atlas_charts.cpp
  src/bake/atlas_packing.cpp
  src/bake/atlas_raster.cpp
  src/bake/lightmap_atlas.cpp
  src/bake/lightmap_fill.cpp
)
