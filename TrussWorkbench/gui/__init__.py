"""The GUI of TrussWorkbench: the only package that imports FreeCADGui, PySide or pivy.

``workbench`` registers the toolbar and menu, ``commands`` the Truss_* commands,
``view_providers`` the tree icons, colours and double-click editing, ``task_panels`` the
parameter editors, ``progress`` the solve progress dialog, ``errors`` the Lattice2-style error
reporting, ``resources`` the icon and .ui file paths.
"""
