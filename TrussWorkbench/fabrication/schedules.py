"""Cut list and node schedule as CSV (Python's csv module) and as FreeCAD spreadsheets.

CSV: the header line is bare (``group,length,count,min,max,total,members``); in the rows the
text fields are quoted and the numbers are not (``csv.QUOTE_NONNUMERIC``), numbers rounded to
``decimals`` places and written as the shortest decimal that reads back to that value, lines
end in "\\n".  ``members`` holds the member labels ("M0000 M0004") in one field.  Spreadsheet
``exportFile`` would write tabs and no quotes, so it is not used for CSV.

Spreadsheets (``write_cells``, which the cut list of a Truss and the member table of a
StructuralCheck use too): a FreeCAD sheet has 16,384 rows, so a longer table continues in
column blocks to the right (``SheetLayout``), every row in order, the header over each block;
past ``MAX_SHEET_CELLS`` cells the sheet shows the first rows and a note says where the whole
table is (the CSV files always hold every row).  The spreadsheet functions need a FreeCAD
sheet (App only, no GUI); the CSV functions do not.
"""

import csv
import io
import math
import re
import zipfile

CUTLIST_HEADER = ["group", "length", "count", "min", "max", "total", "members"]
NODE_HEADER = ["node", "x", "y", "z", "valence", "min_angle", "members", "angles"]
ANGLE_DECIMALS = 3


def _number(value, decimals):
    value = round(float(value), decimals)
    return 0.0 if value == 0 else value       # no "-0.0" in a schedule


def _angle_text(value):
    """An angle in degrees as text, the shortest form of its rounded value."""
    return repr(_number(value, ANGLE_DECIMALS))


def cutlist_rows(fab, decimals=6):
    """Rows of the cut list (without the header): text and float/int values."""
    labels = fab.members.labels
    return [[g.id, _number(g.length, decimals), int(g.count), _number(g.min, decimals),
             _number(g.max, decimals), _number(g.total, decimals),
             " ".join(labels[m] for m in g.members)] for g in fab.groups]


def node_rows(fab, decimals=6):
    """Rows of the node schedule (without the header)."""
    nodes, member_labels = fab.nodes, fab.members.labels
    rows = []
    for label, p, valence, members, angles, smallest in zip(
            nodes.labels, nodes.V.tolist(), nodes.valence.tolist(), nodes.members,
            nodes.angles, nodes.min_angle.tolist()):
        rows.append([label, _number(p[0], decimals), _number(p[1], decimals),
                     _number(p[2], decimals), int(valence),
                     "" if math.isnan(smallest) else _number(smallest, ANGLE_DECIMALS),
                     " ".join(member_labels[m] for m in members.tolist()),
                     " ".join(_angle_text(a) for a in angles.tolist())])
    return rows


def write_csv(path, header, rows):
    with open(path, "w", newline="", encoding="utf-8") as handle:
        csv.writer(handle, lineterminator="\n").writerow(header)
        csv.writer(handle, quoting=csv.QUOTE_NONNUMERIC, lineterminator="\n").writerows(rows)
    return path


def write_cutlist_csv(fab, path, decimals=6):
    """Write the cut list (one row per length group) to ``path``; returns ``path``."""
    return write_csv(path, CUTLIST_HEADER, cutlist_rows(fab, decimals))


def write_node_csv(fab, path, decimals=6):
    """Write the node schedule (one row per node) to ``path`` (``<name>-nodes.csv``)."""
    return write_csv(path, NODE_HEADER, node_rows(fab, decimals))


def column_name(index):
    """Spreadsheet column name of a 0-based index: 0 -> A, 25 -> Z, 26 -> AA."""
    name = ""
    index += 1
    while index:
        index, rest = divmod(index - 1, 26)
        name = chr(ord("A") + rest) + name
    return name


# A FreeCAD Spreadsheet::Sheet has rows 1..16384 and columns A..ZZ (0.20, 1.0 and 1.1:
# sheet.set("A16385", ...) raises "Invalid row specification").
SHEET_ROWS = 16384
SHEET_COLUMNS = 702
BLOCK_ROWS = SHEET_ROWS - 1         # table rows per column block, below its header
# Every cell costs about 1.5 KB of memory and 10-35 us to write and recompute (0.20 to 1.1,
# measured): a sheet holds at most this many cells of one table, about 62,500 rows of 8
# columns (0.75 GB); the CSV files hold every row.
MAX_SHEET_CELLS = 500_000
FILLED = "FilledRows"               # the sheet property that remembers the rows it shows


class SheetLayout:
    """Where a table of ``width`` columns and ``rows`` rows goes in a Spreadsheet.

    The header is in row 1 and the table rows below it.  A table longer than the 16,383 rows
    under the header continues in column blocks to the right, each block as wide as the table
    with the header again in its row 1 and one empty column before it: 8 columns hold rows
    1-16,383 in A:H, rows 16,384-32,766 in J:Q, and so on, in order.  A table of more than
    ``MAX_SHEET_CELLS`` cells shows its first ``shown`` rows, and row 1 of the column after
    the last block (``note_address``) says so and where the whole table is.
    """

    def __init__(self, width, rows):
        self.width, self.rows = int(width), int(rows)
        stride = self.width + 1
        fit = min((SHEET_COLUMNS + 1) // stride * BLOCK_ROWS, MAX_SHEET_CELLS // self.width)
        self.shown = min(self.rows, fit)
        self.blocks = max(1, -(-self.shown // BLOCK_ROWS))
        self.note_address = f"{column_name(self.blocks * stride)}1"

    @property
    def truncated(self):
        return self.shown < self.rows

    def columns(self, block):
        """The column names of one block, in table order."""
        first = block * (self.width + 1)
        return [column_name(first + j) for j in range(self.width)]

    def address(self, row, column=0):
        """The cell of table row ``row`` (0-based, below the header) and column ``column``."""
        block, offset = divmod(int(row), BLOCK_ROWS)
        return f"{column_name(block * (self.width + 1) + column)}{offset + 2}"

    def header_ranges(self):
        """"A1:H1", "J1:Q1", ...: the header of every block."""
        return [f"{names[0]}1:{names[-1]}1" for names in map(self.columns, range(self.blocks))]

    def cells(self):
        """Every address the table may fill (header, shown rows, the note)."""
        addresses = [self.note_address]
        for block in range(self.blocks):
            count = min(BLOCK_ROWS, self.shown - block * BLOCK_ROWS)
            for column in self.columns(block):
                addresses += [f"{column}{r}" for r in range(1, count + 2)]
        return addresses


def note_text(layout, where):
    """The note of a table the sheet cannot hold whole."""
    return (f"'Rows 1 to {layout.shown:,} of {layout.rows:,} shown: a sheet holds at most "
            f"{MAX_SHEET_CELLS:,} cells of a table. {where}").rstrip()


def cell_texts(header, rows, note=""):
    """{cell: text} of ``header`` and ``rows`` laid out by SheetLayout, as
    Spreadsheet::Sheet.set takes them (and getContents gives them back); ``note`` says where
    the whole table is, written only when the sheet cannot hold it."""
    layout = SheetLayout(len(header), len(rows))
    cells = {}
    for block in range(layout.blocks):
        columns = layout.columns(block)
        cells.update((f"{column}1", title) for column, title in zip(columns, header))
        first = block * BLOCK_ROWS
        for r, row in enumerate(rows[first:min(first + BLOCK_ROWS, layout.shown)], start=2):
            for column, value in zip(columns, row):
                # a leading apostrophe keeps text text (a label list like "45.0" or "M0001")
                if isinstance(value, str):
                    cells[f"{column}{r}"] = f"'{value}" if value else ""
                else:
                    cells[f"{column}{r}"] = repr(value)
    if layout.truncated:
        cells[layout.note_address] = note_text(layout, note)
    return cells


def write_cells(sheet, header, rows, note=""):
    """Make a Spreadsheet::Sheet hold ``header`` and ``rows`` (SheetLayout: column blocks past
    16,383 rows; ``note`` says where the whole table is when it is longer than the sheet can
    hold).  Returns the SheetLayout.

    A sheet filled before is refilled: a cell that holds its text already is left alone (every
    cell written is a change signal the GUI answers), a cell of the previous table that the
    new one does not use is cleared, and cells that did not exist are written all at once
    (``bulk_write``).  The sheet remembers the rows it shows in the hidden ``FilledRows``
    (FreeCAD 0.20's Sheet has no getUsedCells).  Sheet.clearAll, which also removes the
    sheet's own properties (a cut list's link to its truss), is used only on a sheet that has
    none, to clear more than ``CLEAR_ALL_ABOVE`` cells at once."""
    layout = SheetLayout(len(header), len(rows))
    wanted = cell_texts(header, rows, note)
    if hasattr(sheet, FILLED):
        existing = set(SheetLayout(len(header), getattr(sheet, FILLED)).cells())
    else:           # a new sheet, or one filled by an older version: read what it holds
        existing = set(re.findall(r'<Cell address="([A-Z]+[0-9]+)"', sheet.cells.Content))
    stale = existing.difference(wanted)
    if len(stale) > CLEAR_ALL_ABOVE and len(stale) > len(wanted) and _only_cells(sheet):
        sheet.clearAll()    # 3 us a cell; one clear costs 12 us, 50 us in a sheet of 500,000
        existing, stale = set(), ()
    if not hasattr(sheet, FILLED):
        sheet.addProperty("App::PropertyInteger", FILLED, "Truss",
                          "Rows of the table this sheet shows (the workbench refills it)")
        sheet.setEditorMode(FILLED, 2)
    for cell in stale:
        if sheet.getContents(cell):
            sheet.clear(cell)
    if getattr(sheet, FILLED) != layout.shown:
        setattr(sheet, FILLED, layout.shown)
    new = []
    for cell, text in wanted.items():
        if cell not in existing:
            if text:
                new.append((cell, text))
        elif not _holds(sheet.getContents(cell), text):
            sheet.set(cell, text)       # in place: a cell written over by bulk_write leaks
    bulk_write(sheet, new)
    return layout


CLEAR_ALL_ABOVE = 20_000
_CELL_NAME = re.compile(r"[A-Z]{1,2}[0-9]{1,5}")
_DYNAMIC, _TRANSIENT = 21, 24       # Property::PropDynamic, PropTransient (0.20 to 1.1)


def _only_cells(sheet):
    """The sheet has no property of its own but FilledRows: Sheet.clearAll removes every
    dynamic property with the cells (a cut list's link to its truss)."""
    for name in sheet.PropertiesList:
        if name == FILLED or _CELL_NAME.fullmatch(name):
            continue
        status = sheet.getPropertyStatus(name)
        if _DYNAMIC in status and _TRANSIENT not in status:
            return False
    return True


def _holds(contents, text):
    """True when a cell's contents are what ``sheet.set(cell, text)`` would give.  The
    apostrophe that marks text is dropped by 0.20's getContents and added to every text cell
    by 1.0's, so it is left out of the comparison."""
    return _without_mark(contents) == _without_mark(text)


def _without_mark(text):
    return text[1:] if text.startswith("'") else text


_XML_ESCAPES = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;",
                              "\n": "&#10;", "\r": "&#13;", "\t": "&#9;"})
_NOT_IN_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff\ud800-\udfff]")


def bulk_write(sheet, cells):
    """Write (cell, text) pairs into cells of ``sheet`` that hold nothing yet, in one change:
    the cells' saved form (what Sheet.dumpPropertyContent("cells") gives, the XML of an FCStd)
    read back with restorePropertyContent.  Each text is what ``sheet.set`` takes, which is
    how FreeCAD reads a saved cell back (0.20, 1.0 and 1.1).  Twice as fast as ``sheet.set``
    per cell on 1.0, as fast on 0.20 and 1.1, and one change signal instead of one per cell.
    A cell that exists already is replaced and its old cell leaks: write those with set.  A
    text XML cannot carry (a control character) goes through ``sheet.set``."""
    cells = list(cells)
    body = "\n".join(f'<Cell address="{cell}" content="{text.translate(_XML_ESCAPES)}"/>'
                     for cell, text in cells)
    if _NOT_IN_XML.search(body):
        for cell, text in cells:
            if _NOT_IN_XML.search(text):
                sheet.set(cell, text)
        cells = [(cell, text) for cell, text in cells if not _NOT_IN_XML.search(text)]
        body = "\n".join(f'<Cell address="{cell}" content="{text.translate(_XML_ESCAPES)}"/>'
                         for cell, text in cells)
    if not cells:
        return
    xml = ('<?xml version="1.0" encoding="utf-8"?>\n<Content>\n'
           f'<Cells Count="{len(cells)}">\n{body}\n</Cells>\n</Content>\n')
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_STORED) as archive:
        archive.writestr("Persistence.xml", xml.encode("utf-8"))
    sheet.restorePropertyContent("cells", buffer.getvalue())


def _fill_sheet(doc, name, label, header, rows, where):
    sheet = doc.getObject(name)
    if sheet is None or sheet.TypeId != "Spreadsheet::Sheet":
        sheet = doc.addObject("Spreadsheet::Sheet", name)
    sheet.Label = label
    write_cells(sheet, header, rows, note=where)
    return sheet


def cutlist_sheet(doc, fab, name="CutList", decimals=6):
    """The cut list as a Spreadsheet::Sheet in ``doc`` (created, or refilled)."""
    return _fill_sheet(doc, name, "Cut list", CUTLIST_HEADER, cutlist_rows(fab, decimals),
                       "write_cutlist_csv writes them all.")


def node_sheet(doc, fab, name="NodeSchedule", decimals=6):
    """The node schedule as a Spreadsheet::Sheet in ``doc``."""
    return _fill_sheet(doc, name, "Node schedule", NODE_HEADER, node_rows(fab, decimals),
                       "write_node_csv writes them all.")
