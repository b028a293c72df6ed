"""Issue 12, point 7: the Truss strings really pass through Qt's translate().  A test
translator installed before the workbench loads marks every string of the Truss contexts
(scripts/translation.py); menus, tool tips, panels and dialogs must show the marked texts."""

import pytest

from gui_harness import run_gui

MARK = "\u00bb"
# what a panel shows that is not a static text of ours: the object's Status (App text, no Qt)
# and the side names of the Boundary
DYNAMIC = {"status", "sides"}


@pytest.fixture(scope="module")
def translated(tmp_path_factory):
    rc, result, log = run_gui("translation.py", tmp_path_factory.mktemp("translation"),
                              timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_every_command_menu_text_and_tool_tip_is_translated(translated):
    commands = translated["commands"]
    # 8 of the chain, Edit, 3 exports, Send to FEM
    assert len(commands) == 13 and set(translated["actions"]) == set(commands)
    for name, (text, tooltip) in translated["actions"].items():
        menu, tip = commands[name]
        assert text == MARK + menu, name
        # FreeCAD formats the tool tip (0.20 adds the title in <h3>, 1.0 wraps the lines)
        assert MARK + tip[:24] in tooltip, (name, tooltip)
    assert MARK + "&Truss" in translated["menus"]


def untranslated(rows):
    return [row for row in rows if row[0] not in DYNAMIC and not row[2].startswith(MARK)]


def test_task_panel_labels_tool_tips_and_buttons_are_translated(translated):
    for panel in ("boundary_panel", "form_panel"):
        rows = translated[panel]
        assert len(rows) > 8, rows
        assert untranslated(rows) == [], panel
    boundary = {(name, kind): text for name, kind, text in translated["boundary_panel"]}
    assert boundary[("groupCorners", "title")] == MARK + "Corners"
    assert boundary[("labelTopology", "text")] == MARK + "Topology"
    assert boundary[("cornersAutomatic", "text")] == MARK + "Automatic"


def test_the_export_dialogs_are_translated(translated):
    assert translated["export_dialogs"] == [
        {"title": MARK + "Export truss to STEP", "filter": MARK + "STEP (*.step *.stp)"},
        {"title": MARK + "Export truss to IFC", "filter": MARK + "IFC (*.ifc)"},
        {"title": MARK + "Export cut list", "filter": MARK + "CSV (*.csv)"}]
