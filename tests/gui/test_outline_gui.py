"""A pentagon drawn as one closed sketch goes through the Truss commands in the real GUI
(scripts/outline.py): five sides, a patch laid by member length, a valid form finding."""

import pytest

from gui_harness import run_gui


@pytest.fixture(scope="module")
def outline(tmp_path_factory):
    rc, result, log = run_gui("outline.py", tmp_path_factory.mktemp("outline"), timeout=180)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_a_five_line_sketch_makes_a_five_sided_truss_patch(outline):
    for command, (valid, status) in outline["made"].items():
        assert valid and status.startswith("OK"), (command, status)
    assert outline["sides"] == 5
    # the loop is 5 x 4702 mm: about 40 members along it
    assert outline["spacing"] == pytest.approx(590.0)
    assert outline["pattern"] == "diamond"
    assert outline["families"] == ["diagonals", "antidiagonals", "boundary"]
    assert "spacing=590.0" in outline["console"]
    assert outline["vertices"] > 100
    assert outline["dialogs"] == []
