"""The pure numerical core: numpy and scipy only, never FreeCAD or openmesh."""
