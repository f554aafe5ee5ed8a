MeshVersionFormatted 2
Dimension 2
SolAtVertices
1000000000
1 3
1 0 1
End
