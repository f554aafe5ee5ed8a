MeshVersionFormatted 2
Dimension 2
SolAtVertices
3
2 1 7
End
