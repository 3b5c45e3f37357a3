# dem/engine: the DEM itself (no CGAL, no TOML); dem/lab: the virtual laboratory built on it.
add_subdirectory(engine)
add_subdirectory(lab)
