"""The openmesh-blocked test lane (`make test-no-openmesh`): with TRUSS_BLOCK_OPENMESH=1 and this
folder on PYTHONPATH, openmesh is not installed as far as this interpreter and every child
process it starts can tell (they inherit both), as on a FreeCAD AppImage or 1.x build where the
user got numpy and scipy but could not build OpenMesh: `import openmesh` raises Python's own
ModuleNotFoundError, `importlib.util.find_spec("openmesh")` is None and importlib.metadata
knows no openmesh distribution (FreeCAD 1.1's Addon Manager asks both ways; a finder that
raised instead broke it).  TRUSS_BLOCK_IFCOPENSHELL=1 hides ifcopenshell the same way (the IFC
export's tests without it: tests/core/test_ifc_optional.py)."""

import os
import sys

BLOCKED = {module for module, variable in (("openmesh", "TRUSS_BLOCK_OPENMESH"),
                                           ("ifcopenshell", "TRUSS_BLOCK_IFCOPENSHELL"))
           if os.environ.get(variable) == "1"}

if BLOCKED:
    class BlockModules:
        """A meta path finder that finds what ``finder`` finds, except the BLOCKED modules."""

        def __init__(self, finder):
            self.finder = finder

        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in BLOCKED:
                return None
            return self.finder.find_spec(name, path, target)

        def find_distributions(self, *args, **kwargs):
            found = getattr(self.finder, "find_distributions", lambda *a, **k: ())
            return (dist for dist in found(*args, **kwargs)
                    if (dist.metadata["Name"] or "").lower() not in BLOCKED)

        def __getattr__(self, attribute):          # invalidate_caches and the like
            return getattr(self.finder, attribute)

    # (a finder with only the old find_module, as FEM's FemMigrateApp, is left as it is)
    sys.meta_path[:] = [BlockModules(finder) if hasattr(finder, "find_spec") else finder
                        for finder in sys.meta_path]
