"""Mesh files and half-edge checks.  ``openmesh_adapter`` is the only module importing openmesh;
it is not imported here, so this package imports without openmesh installed."""
