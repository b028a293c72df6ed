"""The cut list of a Truss as a Spreadsheet in the document, refilled at every recompute.

``make_truss`` adds the sheet; the sheet links back to its truss (property ``Truss``), so it
comes after the truss in the recompute order and the truss can refill it while it recomputes
(a link from the truss to the sheet would make the sheet an input of the truss, and filling
it would touch the truss again).  The group cells take the group's colour in the 3D view and
in the fabrication PNG: the sheet is the legend of the colours.
"""

from ..fabrication.schedules import CUTLIST_HEADER, column_name, cutlist_rows, write_cells

LINK = "Truss"
FILLED = "FilledRows"


def add_cutlist_sheet(truss):
    """A new Spreadsheet ``<truss name>CutList`` linked to ``truss``; returns it."""
    doc = truss.Document
    sheet = doc.addObject("Spreadsheet::Sheet", truss.Name + "CutList")
    sheet.addProperty("App::PropertyLink", LINK, "Truss",
                      "The truss whose cut list this sheet shows (refilled at its recompute)")
    setattr(sheet, LINK, truss)
    sheet.Label = f"{truss.Label} cut list"
    return sheet


def sheets_of(truss):
    """The cut-list sheets that link to ``truss``."""
    return [obj for obj in truss.InList
            if obj.TypeId == "Spreadsheet::Sheet" and getattr(obj, LINK, None) == truss]


def fill_cutlist_sheets(truss, fab, colours):
    """Refill every cut-list sheet of ``truss`` (groups, lengths, counts, members), its group
    cells in the groups' ``colours`` ((g, 3 or 4) floats 0..1).  Returns the sheets."""
    sheets = sheets_of(truss)
    rows = cutlist_rows(fab)
    for sheet in sheets:
        fill_sheet(sheet, CUTLIST_HEADER, rows)
        for row, colour in enumerate(colours[:len(rows)], start=2):
            sheet.setBackground(f"A{row}", tuple(float(c) for c in colour[:3]) + (1.0,))
        sheet.setStyle(f"A1:{column_name(len(CUTLIST_HEADER) - 1)}1", "bold")
    return sheets


def fill_sheet(sheet, header, rows):
    """Replace the cells of ``sheet`` by ``header`` and ``rows`` (Sheet.clearAll would also
    remove the sheet's own properties, its link to the truss among them)."""
    columns = [column_name(i) for i in range(len(header))]
    # FreeCAD 0.20's Sheet has no getUsedCells: the sheet remembers how many rows it holds
    if FILLED not in sheet.PropertiesList:
        sheet.addProperty("App::PropertyInteger", FILLED, "Truss", "Rows the cut list filled")
        sheet.setEditorMode(FILLED, 2)
    for r in range(1, getattr(sheet, FILLED) + 2):
        for column in columns:
            sheet.clear(f"{column}{r}")
    setattr(sheet, FILLED, len(rows))
    write_cells(sheet, header, rows)
