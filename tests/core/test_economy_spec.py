"""The spec's [economy] table: defaults from [truss], and one clear error per bad value."""

import pytest

from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.spec import parse_spec

BASE = {
    "units": "m",
    "boundary": {"sides": [{"points": [[0, 0, 0], [1, 0, 0]]}, {"points": [[1, 0, 0], [1, 1, 0]]},
                           {"points": [[1, 1, 0], [0, 1, 0]]}, {"points": [[0, 1, 0], [0, 0, 0]]}]},
    "mesh": {"divisions": [4, 4]},
    "truss": {"group_tolerance": 0.005},
}


def spec_with(economy):
    return parse_spec(dict(BASE, economy=economy), where="test.toml")


def test_no_table_no_step():
    assert parse_spec(dict(BASE), where="test.toml").economy is None


def test_defaults_follow_the_group_tolerance():
    economy = spec_with({}).economy
    assert economy.max_groups == "auto"
    assert economy.tolerance == pytest.approx(0.0025)       # half the 5 mm window
    assert economy.max_shape_change == pytest.approx(0.005)
    assert economy.symmetry is True and economy.exact_prescribed is False
    settings = spec_with({"max_groups": 12, "tolerance": 0.001}).economy.settings()
    assert settings.max_groups == 12 and settings.tolerance == 0.001


@pytest.mark.parametrize("table, message", [
    ({"max_groups": 0},
     'economy.max_groups must be "auto" or a whole number from 1 to 100000, got 0'),
    ({"max_groups": "some"}, "economy.max_groups must be"),
    ({"max_groups": 2.5}, "economy.max_groups must be"),
    ({"tolerance": -1}, "economy.tolerance must be from 1e-06 to 100 m, got -1"),
    ({"max_shape_change": -0.1}, "economy.max_shape_change must be from 0 to 1000 m, got -0.1"),
    ({"symmetry": "yes"}, "economy.symmetry must be true or false"),
    ({"groups": 3}, "unknown key `economy.groups`"),
])
def test_bad_values_name_the_key(table, message):
    with pytest.raises(SpecError) as error:
        spec_with(table)
    assert message in str(error.value)
    assert str(error.value).startswith("test.toml: ")


def test_a_default_out_of_range_names_the_key_to_give():
    """The tolerance's default is half the group tolerance: a 1 micron group tolerance makes a
    0.5 micron default, below the range; `solve` said nothing and `run` failed in
    make_economy.  Refused at the spec, naming the key to give."""
    data = dict(BASE, truss={"group_tolerance": 1e-6}, economy={})
    with pytest.raises(SpecError, match=r"test.toml: economy.tolerance \(its default\) must be "
                                        r"from 1e-06 to 100 m, got 5e-07; give "
                                        r"economy.tolerance"):
        parse_spec(data, where="test.toml")
    data["economy"] = {"tolerance": 0.001}
    assert parse_spec(data, where="test.toml").economy.tolerance == 0.001
