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

# Plain statements at the top level, no comprehension: as a FreeCAD Mod's Init.py
# (tests/freecad/test_addon_manager.py) this file is exec'd with locals apart from its globals,
# where a comprehension, class body or method cannot see the names bound here.
BLOCKED = set()
for module, variable in (("openmesh", "TRUSS_BLOCK_OPENMESH"),
                         ("ifcopenshell", "TRUSS_BLOCK_IFCOPENSHELL")):
    if os.environ.get(variable) == "1":
        BLOCKED.add(module)

if BLOCKED:
    class BlockModules:
        """A meta path finder that finds what ``finder`` finds, except the ``blocked`` modules
        (handed in, for the reason above)."""

        def __init__(self, finder, blocked):
            self.finder = finder
            self.blocked = frozenset(blocked)

        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in self.blocked:
                return None
            return self.finder.find_spec(name, path, target)

        def find_distributions(self, *args, **kwargs):
            found = getattr(self.finder, "find_distributions", lambda *a, **k: ())
            return (dist for dist in found(*args, **kwargs)
                    if (dist.metadata["Name"] or "").lower() not in self.blocked)

        def __getattr__(self, attribute):          # invalidate_caches and the like
            return getattr(self.finder, attribute)

    # (a finder with only the old find_module, as FEM's FemMigrateApp, is left as it is)
    wrapped = []
    for finder in sys.meta_path:
        wrapped.append(BlockModules(finder, BLOCKED) if hasattr(finder, "find_spec") else finder)
    sys.meta_path[:] = wrapped
