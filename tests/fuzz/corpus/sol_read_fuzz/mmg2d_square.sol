MeshVersionFormatted
 2

Dimension
 2

SolAtVertices
5
1 3
 100 0 1
 100 0.5 4
 1 0 1
 4 -1 1
 2.5 1.25e-3 0.0001


End
