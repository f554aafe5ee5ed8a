# The unit square (edge refs 1-4) with a circular hole of radius 0.3 (ref 5): the geometry of
# docs/geometry.md's solver-loop table.
point 1 0 0
point 2 1 0
point 3 1 1
point 4 0 1
segment 1 2 1
segment 2 3 2
segment 3 4 3
segment 4 1 4
circle 0.5 0.5 0.3 5
