MeshVersionFormatted 2
Dimension 3
SolAtVertices
1
1 3
1 0 1 0.5 0 1
End
