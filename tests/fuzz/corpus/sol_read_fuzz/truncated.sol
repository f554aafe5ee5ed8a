MeshVersionFormatted 2
Dimension 2
SolAtVertices
3
1 3
1.5 0.25 1.5
1.5 0.25