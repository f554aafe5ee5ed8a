MeshVersionFormatted 2
Dimension 2
SolAtVertices
1
1 1
0.5
End
