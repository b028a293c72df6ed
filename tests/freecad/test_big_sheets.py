"""Tables longer than a FreeCAD Spreadsheet (16,384 rows) in the sheets the workbench fills
(issue 22, item 3): fabrication.schedules.write_cells, which the StructuralCheck's member table,
the Truss's cut list and the schedule sheets use, continues the rows in column blocks to the
right (the header over each block, one empty column between), every row in order; past
MAX_SHEET_CELLS cells the sheet shows the first rows and a note says where the whole table is.
A `run` of 25,673 members with [analysis] stopped with "internal error: RuntimeError:
StructuralCheck: ValueError: Invalid row specification" before.
"""

import time
import types

import pytest

from conftest import FreeCAD

import Part
import TrussWorkbench as tw
from TrussWorkbench.analysis.outputs import ANALYSIS_HEADER
from TrussWorkbench.fabrication import schedules
from TrussWorkbench.objects import cutlist_sheet


def member_rows(count, shift=0.0):
    """Rows like analysis_rows: three labels and five numbers, all different per row."""
    return [[f"M{k:04d}", f"N{k:04d}", f"N{k + 1:04d}", round(1000.0 + 0.001 * k + shift, 6),
             round(-1.5 - k * 1e-3, 6), 0.0, 12.5 + shift, round(k / count, 6)]
            for k in range(count)]


def read_back(sheet, layout):
    """Every shown row of the sheet, in table order, as the sheet gives it back."""
    return [[sheet.get(layout.address(k, j)) for j in range(layout.width)]
            for k in range(layout.shown)]


def same_rows(got, rows):
    return len(got) == len(rows) and all(
        g[:3] == r[:3] and all(abs(float(a) - b) <= 1e-9 for a, b in zip(g[3:], r[3:]))
        for g, r in zip(got, rows))


def test_twenty_thousand_rows_read_back_whole_and_in_order(doc):
    sheet = doc.addObject("Spreadsheet::Sheet", "Members")
    rows = member_rows(20000)
    layout = schedules.write_cells(sheet, ANALYSIS_HEADER, rows)
    sheet.recompute()
    assert sheet.isValid() and (layout.shown, layout.blocks) == (20000, 2)
    assert same_rows(read_back(sheet, layout), rows)
    # where a person finds them: rows 1-16,383 in A:H, the rest in J:Q, the header over both
    assert [sheet.get(f"{c}1") for c in "ABCDEFGH"] == ANALYSIS_HEADER
    assert [sheet.get(f"{c}1") for c in "JKLMNOPQ"] == ANALYSIS_HEADER
    assert (sheet.get("A2"), sheet.get("A16384"), sheet.get("J2"), sheet.get("J3618")) == \
        ("M0000", "M16382", "M16383", "M19999")
    assert sheet.getContents("I2") == "" and sheet.getContents("J3619") == ""
    assert sheet.getContents("A16384") and not sheet.getContents(layout.note_address)


def test_a_refill_writes_changes_and_clears_what_the_new_table_does_not_use(doc):
    sheet = doc.addObject("Spreadsheet::Sheet", "Members")
    schedules.write_cells(sheet, ANALYSIS_HEADER, member_rows(20000))
    sheet.recompute()
    for count, shift in ((17000, 0.5), (33000, 0.25), (100, 0.0)):
        rows = member_rows(count, shift)
        layout = schedules.write_cells(sheet, ANALYSIS_HEADER, rows)
        sheet.recompute()
        assert same_rows(read_back(sheet, layout), rows), count
        assert sheet.getContents(layout.address(count, 0)) == ""       # nothing left after it
        assert sheet.FilledRows == count
    assert all(sheet.getContents(cell) == "" for cell in ("J1", "J2", "S1", "A102", "H16384"))


def test_a_table_beyond_the_cell_limit_shows_its_first_rows_and_says_so(doc, monkeypatch):
    monkeypatch.setattr(schedules, "MAX_SHEET_CELLS", 8 * 20000)
    sheet = doc.addObject("Spreadsheet::Sheet", "Members")
    rows = member_rows(25000)
    layout = schedules.write_cells(sheet, ANALYSIS_HEADER, rows, note="See the CSV.")
    sheet.recompute()
    assert (layout.shown, layout.blocks, layout.note_address) == (20000, 2, "S1")
    assert same_rows(read_back(sheet, layout), rows[:20000])
    assert sheet.get("S1") == ("Rows 1 to 20,000 of 25,000 shown: a sheet holds at most "
                               "160,000 cells of a table. See the CSV.")
    # a table that fits again takes the note away
    layout = schedules.write_cells(sheet, ANALYSIS_HEADER, rows[:50])
    sheet.recompute()
    assert sheet.getContents("S1") == "" and sheet.getContents("J2") == ""


def test_texts_that_xml_escapes_and_numbers_that_read_back_as_numbers(doc):
    sheet = doc.addObject("Spreadsheet::Sheet", "Odd")
    header = ["a", "b", "c"]
    rows = [["45.0", 1.5, 'it\'s <&> "q"\tx'], ["=1+1", -0.0, "Zugstäbe ø"], ["", 1e-07, "\x01"]]
    schedules.write_cells(sheet, header, rows)
    sheet.recompute()
    assert [sheet.get(c) for c in ("A2", "B2", "C2")] == ["45.0", 1.5, 'it\'s <&> "q"\tx']
    assert [sheet.get(c) for c in ("A3", "C3")] == ["=1+1", "Zugstäbe ø"]
    assert sheet.get("B3") == 0 and sheet.get("B4") == 1e-07 and sheet.getContents("A4") == ""
    assert sheet.getContents("C4").endswith("\x01")


def test_thirty_thousand_rows_are_written_in_bulk(doc):
    """The issue's size, its time printed (pytest -s; nothing is asserted about it)."""
    sheet = doc.addObject("Spreadsheet::Sheet", "Members")
    rows = member_rows(30000)
    start = time.perf_counter()
    layout = schedules.write_cells(sheet, ANALYSIS_HEADER, rows)
    written = time.perf_counter()
    sheet.recompute()
    done = time.perf_counter()
    print(f"\n30,000 rows x 8 columns: write {written - start:.2f} s, recompute "
          f"{done - written:.2f} s (FreeCAD {'.'.join(FreeCAD.Version()[:3])})")
    assert layout.shown == 30000 and sheet.get(layout.address(29999, 0)) == "M29999"


def test_a_cut_list_of_more_groups_than_rows_keeps_its_colours_and_headers(doc):
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (1000, 0, 0), (1000, 1000, 0), (0, 1000, 0),
                                     (0, 0, 0)]])
    patch = tw.make_patch(tw.make_boundary(doc, [frame]), divisions=(2, 2))
    truss = tw.make_truss(tw.make_form_finding(patch, steps=0, mode="none"))
    doc.recompute()
    count = 17000
    groups = [types.SimpleNamespace(id=f"G{g + 1:05d}", length=1000.0 + g, count=1,
                                    min=1000.0 + g, max=1000.0 + g, total=1000.0 + g,
                                    members=[g]) for g in range(count)]
    fab = types.SimpleNamespace(groups=groups, members=types.SimpleNamespace(
        labels=[f"M{m:05d}" for m in range(count)]))
    colours = [((g % 7) / 7.0, 0.5, 1.0 - (g % 5) / 5.0) for g in range(count)]
    (sheet,) = cutlist_sheet.fill_cutlist_sheets(truss, fab, colours)
    sheet.recompute()
    assert sheet.Truss == truss                              # the link is kept
    assert (sheet.get("A16384"), sheet.get("I2"), sheet.get("I618")) == \
        ("G16383", "G16384", "G17000")
    assert sheet.get("O618") == "M16999"
    for cell, g in (("A2", 0), ("A16384", 16382), ("I2", 16383), ("I618", 16999)):
        assert sheet.getBackground(cell)[:3] == pytest.approx(colours[g], abs=1e-6), cell
    assert "bold" in sheet.getStyle("A1") and "bold" in sheet.getStyle("I1")
    assert sheet.get("I1") == "group" and sheet.getContents("H2") == ""


def test_a_structural_check_of_more_members_than_rows(doc):
    """End to end: a flat grid of 19,360 members, its check and its member table."""
    frame = doc.addObject("Part::Feature", "Frame")
    side = 20000.0
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (side, 0, 0), (side, side, 0), (0, side, 0),
                                     (0, 0, 0)]])
    patch = tw.make_patch(tw.make_boundary(doc, [frame]), divisions=(80, 80))
    truss = tw.make_truss(tw.make_form_finding(patch, steps=0, mode="none"), diameter=60,
                          wall=4, node_diameter=150)
    check = tw.make_structural_check(truss)
    doc.recompute()
    invalid = [(o.Name, o.Status) for o in doc.Objects if hasattr(o, "Status") and
               not o.isValid()]
    assert invalid == [] and check.Status.startswith("OK")
    members = truss.MemberCount
    assert members == 19360 == len(check.Utilisations)
    table = check.Table
    layout = schedules.SheetLayout(len(ANALYSIS_HEADER), members)
    labels = [table.get(layout.address(k)) for k in range(members)]
    assert labels == [f"M{k:04d}" for k in range(members)]
    utilisation = [float(table.get(layout.address(k, 7))) for k in range(members)]
    assert utilisation == pytest.approx(list(check.Utilisations), abs=1e-6)
    assert "Touched" not in table.State
    assert truss.isValid() and doc.getObject("TrussCutList").get("A2") == "G01"
