"""The Markdown table writer of the reports."""

import pytest

from isph.analysis import markdown


def test_a_table_has_its_header_rule_and_rows_aligned_as_asked():
    lines = markdown.table(["design", "volume", "note"], [["porous", 0.0348, "a"],
                                                          ["vertical", "0.0411", "b"]],
                           right=range(1, 2))
    assert lines == ["| design | volume | note |", "|---|---:|---|",
                     "| porous | 0.0348 | a |", "| vertical | 0.0411 | b |"]


def test_a_row_of_the_wrong_width_is_refused():
    with pytest.raises(ValueError, match="a row has 2 cells, the header 3"):
        markdown.table(["a", "b", "c"], [["1", "2"]])
