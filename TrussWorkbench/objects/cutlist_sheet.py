"""The cut list of a Truss as a Spreadsheet in the document, refilled at every recompute.

``make_truss`` adds the sheet; the sheet links back to its truss (property ``Truss``), so it
comes after the truss in the recompute order and the truss can refill it while it recomputes
(a link from the truss to the sheet would make the sheet an input of the truss, and filling
it would touch the truss again).  The group cells take the group's colour in the 3D view and
in the fabrication PNG: the sheet is the legend of the colours.
"""

from ..fabrication.schedules import CUTLIST_HEADER, cutlist_rows, write_cells

LINK = "Truss"
WHERE = ("Export cut list (or write_cutlist_csv, or the -cutlist.csv of `run`) writes every "
         "group.")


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
    cells in the groups' ``colours`` ((g, 3 or 4) floats 0..1).  Returns the sheets.

    More groups than a sheet has rows continue in column blocks to the right, each with the
    bold header (fabrication.schedules.SheetLayout).  Only the cells whose content or colour
    changes are written (schedules.write_cells): every cell written is a change signal the
    GUI's sheet view and tree answer (rewriting all 7 x 29 cells of benchmarks/bench_gui.py's
    cut list cost the GUI recompute 0.04-0.1 s, headless 0.002 s)."""
    sheets = sheets_of(truss)
    rows = cutlist_rows(fab)
    for sheet in sheets:
        layout = write_cells(sheet, CUTLIST_HEADER, rows, note=WHERE)
        for row, colour in enumerate(colours[:layout.shown]):
            _set_background(sheet, layout.address(row), tuple(float(c) for c in colour[:3]) +
                            (1.0,))
        for header in layout.header_ranges():
            if "bold" not in (sheet.getStyle(header.split(":")[0]) or ()):
                sheet.setStyle(header, "bold")
    return sheets


def _set_background(sheet, cell, colour):
    current = sheet.getBackground(cell)
    if current is None or any(abs(a - b) > 1e-6 for a, b in zip(current, colour)):
        sheet.setBackground(cell, colour)
