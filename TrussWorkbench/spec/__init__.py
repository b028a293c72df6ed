"""The TOML spec: its file read into frozen dataclasses (``parse.py``: ``load_spec``,
``parse_spec``, ``Spec``), the typed reader every table shares (``reader.py``) and the layout
keys that depend on the boundary (``layout.py``)."""

from .parse import (BoundarySpec, FlowSpec, MeshSpec, RedistributionSpec, SideSpec, Spec,  # noqa: F401
                    SurfaceSpec, TrussSpec, load_spec, parse_spec)
