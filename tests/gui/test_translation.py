"""Issue 12, point 7: the Truss strings really pass through Qt's translate().  A test
translator installed before the workbench loads marks every string of the Truss contexts
(scripts/translation.py); menus, tool tips, panels and dialogs must show the marked texts."""

import os
import sys

import pytest

from gui_harness import ROOT, run_gui

sys.path.insert(0, os.path.join(ROOT, "tools"))
import write_translations  # noqa: E402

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
    # 8 of the chain, Edit, 3 exports, Send to FEM, Help
    assert len(commands) == 14 and set(translated["actions"]) == set(commands)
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


# --- issue 24, point 11: the German translation shipped, Help and What's This -------------

@pytest.fixture(scope="module")
def german(tmp_path_factory):
    rc, result, log = run_gui("language.py", tmp_path_factory.mktemp("language"), timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_the_shipped_translation_has_every_marked_string():
    """tools/write_translations.py was run after the last string changed: the .ts lists what
    the code marks, and its .qm is compiled from it (newer than or as new as the .ts)."""
    contexts = write_translations.marked_strings()
    path = write_translations.ts_path("de")
    with open(path, encoding="utf-8") as stream:
        assert stream.read() == write_translations.ts_text(
            "de", contexts, write_translations.read_translations(path))
    qm = path[:-3] + ".qm"
    assert os.path.getsize(qm) > 1000
    done = write_translations.read_translations(path)
    for command in ("Truss_Boundary", "Truss_Truss", "Truss_Help", "Truss_ExportStep"):
        assert len([key for key in done if key[0] == command]) == 2, command


def test_the_german_qm_loads_and_translates(german):
    qm = german["qm"]
    assert qm["loaded"], qm["path"]
    assert qm["Truss_Truss"] == "Fachwerk" and qm["panel"] == "Durchmesser"


def test_switching_to_german_translates_the_commands(german):
    assert german["locale"] == "German"
    text, tooltip, whats_this = german["german"]["Truss_Truss"]
    assert text == "Fachwerk"
    assert "Stäbe und Knoten" in tooltip and whats_this.startswith("Stäbe und Knoten")
    assert german["german"]["Truss_ExportStep"][0] == "STEP exportieren"
    assert "TrussWorkbench-Dokumentation" in german["german_help_menu"]
    assert german["back_to_english"]["Truss_Truss"][0] == "Truss"


def test_whats_this_explains_each_command(german):
    tables = german["tables"]
    assert set(german["english"]) == set(tables)
    for name, (text, tooltip, whats_this) in german["english"].items():
        menu, explanation = tables[name]
        assert text == menu and whats_this == explanation, name


def test_help_menu_opens_the_user_guide(german):
    # (after FreeCAD's own entries; 1.x's Start workbench adds its entry after ours)
    assert "TrussWorkbench documentation" in german["help_menu"]
    assert german["help_menu"].index("TrussWorkbench documentation") > \
        german["help_menu"].index("&What's This?")
    [path] = german["help_opened"]
    assert os.path.isfile(path) and path.endswith(os.path.join("docs", "freecad-gui.md"))
