"""The openmesh-blocked test lane (`make test-no-openmesh`): with TRUSS_BLOCK_OPENMESH=1 and this
folder on PYTHONPATH, `import openmesh` raises ImportError in this interpreter and in every child
process it starts (they inherit both), as on a FreeCAD AppImage or 1.x build where the user got
numpy and scipy but could not build OpenMesh."""

import os
import sys

if os.environ.get("TRUSS_BLOCK_OPENMESH") == "1":
    class BlockOpenMesh:
        """A meta path finder that refuses openmesh before any other finder sees it."""

        def find_spec(self, name, path=None, target=None):
            if name == "openmesh" or name.startswith("openmesh."):
                raise ModuleNotFoundError(
                    "No module named 'openmesh' (blocked: TRUSS_BLOCK_OPENMESH=1)", name=name)
            return None

    sys.meta_path.insert(0, BlockOpenMesh())
