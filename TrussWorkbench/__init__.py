"""TrussWorkbench: truss structures with equal members on minimal and free-form surfaces.

``import TrussWorkbench as tw`` gives the App-only scripting API (``tw.make_boundary`` and the
other ``make_*`` functions, ``tw.export_step``, ``tw.export_ifc``, ``tw.export_cutlist``).  They
are loaded on first use so that the pure core and ``python3 -m TrussWorkbench solve`` work
without FreeCAD.
"""

__version__ = "0.2.0"

_API = ("make_boundary", "make_patch", "make_network", "make_form_finding", "make_remesh",
        "make_truss", "make_economy", "make_structural_check", "follow_economy", "export_step",
        "export_ifc", "export_cutlist", "make_fem_analysis")


def __getattr__(name):
    if name in _API:
        from .document import make  # on first use: it imports FreeCAD, the core does not
        return getattr(make, name)
    raise AttributeError(f"module 'TrussWorkbench' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_API))
