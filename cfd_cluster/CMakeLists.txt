# CFD cluster: the solver libraries (grid/, numerics/, geometry/, sources/,
# io/), the pilcfd-cfd-solver executable and, later, the bridge.
