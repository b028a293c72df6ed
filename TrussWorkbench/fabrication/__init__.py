"""Fabrication: members and nodes, solids, STEP, cut list and node schedule, pictures.

Importing this package does not import FreeCAD; ``solids`` and ``step_export`` (and the
Spreadsheet functions of ``schedules``) do.  See docs/contracts.md, section Fabrication.
"""

from .members import (Fabrication, MemberTable, NodeTable, Profile, fabricate, member_label,
                      member_table, node_label, node_table, setback)

__all__ = ["Fabrication", "MemberTable", "NodeTable", "Profile", "fabricate", "member_label",
           "member_table", "node_label", "node_table", "setback"]
