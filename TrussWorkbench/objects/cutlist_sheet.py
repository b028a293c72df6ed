"""The cut list of a Truss as a Spreadsheet in the document, refilled at every recompute.

``make_truss`` adds the sheet; the sheet links back to its truss (property ``Truss``), so it
comes after the truss in the recompute order and the truss can refill it while it recomputes
(a link from the truss to the sheet would make the sheet an input of the truss, and filling
it would touch the truss again).  The group cells take the group's colour in the 3D view and
in the fabrication PNG: the sheet is the legend of the colours.
"""

from ..fabrication.schedules import CUTLIST_HEADER, cell_texts, column_name, cutlist_rows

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
    cells in the groups' ``colours`` ((g, 3 or 4) floats 0..1).  Returns the sheets.

    Only the cells whose content or colour changes are written: every cell written is a
    change signal the GUI's sheet view and tree answer (rewriting all 7 x 29 cells of
    benchmarks/bench_gui.py's cut list cost the GUI recompute 0.04-0.1 s, headless 0.002 s)."""
    sheets = sheets_of(truss)
    rows = cutlist_rows(fab)
    for sheet in sheets:
        fill_sheet(sheet, CUTLIST_HEADER, rows)
        for row, colour in enumerate(colours[:len(rows)], start=2):
            _set_background(sheet, f"A{row}", tuple(float(c) for c in colour[:3]) + (1.0,))
        header = f"A1:{column_name(len(CUTLIST_HEADER) - 1)}1"
        if "bold" not in (sheet.getStyle("A1") or ()):
            sheet.setStyle(header, "bold")
    return sheets


def fill_sheet(sheet, header, rows):
    """Make the cells of ``sheet`` hold ``header`` and ``rows`` (Sheet.clearAll would also
    remove the sheet's own properties, its link to the truss among them); cells that already
    hold their text are left alone."""
    columns = [column_name(i) for i in range(len(header))]
    # FreeCAD 0.20's Sheet has no getUsedCells: the sheet remembers how many rows it holds
    if FILLED not in sheet.PropertiesList:
        sheet.addProperty("App::PropertyInteger", FILLED, "Truss", "Rows the cut list filled")
        sheet.setEditorMode(FILLED, 2)
    wanted = cell_texts(header, rows)
    for r in range(1, getattr(sheet, FILLED) + 2):
        for column in columns:
            cell = f"{column}{r}"
            if cell not in wanted and sheet.getContents(cell):
                sheet.clear(cell)
    if getattr(sheet, FILLED) != len(rows):
        setattr(sheet, FILLED, len(rows))
    for cell, text in wanted.items():
        if not _holds(sheet.getContents(cell), text):
            sheet.set(cell, text)


def _holds(contents, text):
    """True when a cell's contents are what ``sheet.set(cell, text)`` would give.  The
    apostrophe that marks text is dropped by 0.20's getContents and added to every text cell
    by 1.0's, so it is left out of the comparison."""
    return _without_mark(contents) == _without_mark(text)


def _without_mark(text):
    return text[1:] if text.startswith("'") else text


def _set_background(sheet, cell, colour):
    current = sheet.getBackground(cell)
    if current is None or any(abs(a - b) > 1e-6 for a, b in zip(current, colour)):
        sheet.setBackground(cell, colour)
