"""Structural check of a truss (numpy and scipy only, no FreeCAD): sections, materials, loads,
a linear 3-D frame solver, EN 1993-1-1 member checks and a CalculiX cross-check.

Units throughout: N, mm, MPa (N/mm^2); densities in kg/m^3.  Callers convert at the edge
(spec units -> mm, N -> kN in reports).
"""
