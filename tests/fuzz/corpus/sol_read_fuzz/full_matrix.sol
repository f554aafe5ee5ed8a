MeshVersionFormatted 2
Dimension 2
SolAtVertices
3
1 4
1 0 0 1
End
