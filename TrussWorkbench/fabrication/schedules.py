"""Cut list and node schedule as CSV (Python's csv module) and as FreeCAD spreadsheets.

CSV: the header line is bare (``group,length,count,min,max,total,members``); in the rows the
text fields are quoted and the numbers are not (``csv.QUOTE_NONNUMERIC``), numbers rounded to
``decimals`` places and written as the shortest decimal that reads back to that value, lines
end in "\\n".  ``members`` holds the member labels ("M0000 M0004") in one field.  Spreadsheet
``exportFile`` would write tabs and no quotes, so it is not used for CSV.

The spreadsheet functions need FreeCAD (App only, no GUI); the CSV functions do not.
"""

import csv
import math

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


def cell_texts(header, rows):
    """{cell: text} of ``header`` in row 1 and ``rows`` below it, from column A, as
    Spreadsheet::Sheet.set takes them (and getContents gives them back)."""
    columns = [column_name(i) for i in range(len(header))]
    cells = {f"{column}1": title for column, title in zip(columns, header)}
    for r, row in enumerate(rows, start=2):
        for column, value in zip(columns, row):
            # a leading apostrophe keeps text text (a label list like "45.0" or "M0001")
            text = value if isinstance(value, str) else repr(value)
            cells[f"{column}{r}"] = f"'{text}" if isinstance(value, str) and text else text
    return cells


def write_cells(sheet, header, rows):
    """``header`` in row 1 and ``rows`` below it, from column A, into a Spreadsheet::Sheet."""
    for cell, text in cell_texts(header, rows).items():
        sheet.set(cell, text)


def _fill_sheet(doc, name, label, header, rows):
    sheet = doc.getObject(name)
    if sheet is None or sheet.TypeId != "Spreadsheet::Sheet":
        sheet = doc.addObject("Spreadsheet::Sheet", name)
    else:
        sheet.clearAll()
    sheet.Label = label
    write_cells(sheet, header, rows)
    return sheet


def cutlist_sheet(doc, fab, name="CutList", decimals=6):
    """The cut list as a Spreadsheet::Sheet in ``doc`` (created, or cleared and refilled)."""
    return _fill_sheet(doc, name, "Cut list", CUTLIST_HEADER, cutlist_rows(fab, decimals))


def node_sheet(doc, fab, name="NodeSchedule", decimals=6):
    """The node schedule as a Spreadsheet::Sheet in ``doc``."""
    return _fill_sheet(doc, name, "Node schedule", NODE_HEADER, node_rows(fab, decimals))
