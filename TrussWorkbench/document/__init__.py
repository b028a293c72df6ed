"""The FreeCAD App side: FreeCAD made importable (``freecad_path.py``), the numpy bridge
(``geometry.py``), the ``make_*`` scripting API (``make.py``) and the ``run`` command's document
(``run.py``).  Never FreeCADGui or Qt."""
