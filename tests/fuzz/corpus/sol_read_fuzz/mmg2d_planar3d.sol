MeshVersionFormatted
 2

Dimension
 3

SolAtVertices
3
2 1 3
 0.5 1 0.25 2 0 0 1
 1.5 10 0 20 0 0 1
 2.5 3 1 4 0 0 1


End
