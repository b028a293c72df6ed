"""FeaturePython proxies of the parametric chain (App only: no FreeCADGui, no Qt).

Their module paths and class names are saved in .FCStd files: never rename one without leaving
an alias behind.
"""
