//! The flat ornament: seeds and their uv Voronoi cells as SVG.
