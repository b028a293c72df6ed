"""The solvers: sparse linear systems, redistribution (alpha_w), the flow, the minimal surface
and the two-phase form finding."""
