MeshVersionFormatted 2

Dimension 2

SolAtVertices
5
2 3 1
0.5 0.5 0.5 2
0.5 0.5 0.5 2
0.5 0.5 0.5 2
0.5 0.5 0.5 2
0.5 0.5 0.5 2

End
