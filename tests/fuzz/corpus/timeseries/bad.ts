# t zr zs_acc
0 0 0
0.1 0.001 nan
0.1 0 0
0.3 1 1
