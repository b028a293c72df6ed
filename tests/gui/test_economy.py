"""The Economy object in the real FreeCAD GUI (scripts/economy.py)."""

from gui_harness import run_gui


def test_economy_object_shows_in_the_tree_with_its_results(tmp_path):
    rc, result, log = run_gui("economy.py", tmp_path, timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    assert result["economy_command_active"] and result["economy_made_by_command"]
    assert result["economy_call_in_console"] and result["follow_in_console"]
    assert len(result["asked"]) == 1 and "Move Truss from FormFinding onto the Economy" in \
        result["asked"][0]
    assert result["truss_surface"] == "Economy"
    assert result["truss_expression"] == [["GroupTolerance", "Economy.Tolerance * 2"]]
    assert all(result["valid"].values()), result["valid"]
    assert result["view_provider"] == "ViewProviderEconomy" and result["visible"]
    assert "Economy" in result["truss_children"]
    assert "FormFinding" in result["economy_children"]
    assert result["status"].startswith("OK: ") and "groups within +-0.5 mm" in result["status"]
    groups = result["groups"]
    # the Truss groups in the Economy's window (twice +-0.5 mm): the groups the step made
    assert groups["window"] == 1.0
    assert groups["met"] and groups["truss"] == groups["after"] < groups["before"]
    assert result["facets"] == 72                    # the 6 x 6 grid's triangles
    # results read-only, inputs editable
    assert result["editor_modes"] == {"GroupsAfter": ["ReadOnly"],
                                      "MaxNodeDistance": ["ReadOnly"], "Tolerance": []}
    assert result["truss_command_active"]
