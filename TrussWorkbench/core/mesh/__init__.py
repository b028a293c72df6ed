"""Triangle meshes and what is computed on them alone: SurfaceMesh, the cotangent operators,
boundary loops, edge flips, constrained triangulation, closest points on a reference mesh."""
