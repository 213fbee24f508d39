"""README.md's table of Toro's tests holds the code's numbers: the box,
gamma and end time of the engine's scene table (`sphpy.scene_defaults`) and
the states and diaphragm of the scenes' exact solutions (`sphpy.exact`)."""

import numpy as np
import pytest

import sphpy
from conftest import ROOT

COLUMNS = ("scene", "rho_left", "v_left", "P_left", "rho_right", "v_right", "P_right", "x0",
           "gamma", "end_time", "box")


def readme_rows():
    rows = {}
    for line in (ROOT / "README.md").read_text().splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if len(cells) == len(COLUMNS) and cells[0].startswith("`toro"):
            name = cells[0].strip("`")
            rows[name] = dict(zip(COLUMNS[1:], map(float, cells[1:])))
    return rows


ROWS = readme_rows()


def test_the_table_has_a_row_for_each_test():
    assert sorted(ROWS) == [f"toro{k}" for k in range(1, 6)]


@pytest.mark.parametrize("scene", sorted(ROWS))
def test_a_row_is_the_codes(scene):
    row = ROWS[scene]
    declared = sphpy.scene_defaults(scene)
    assert (declared["gamma"], declared["end_time"], declared["width"]) == \
        (row["gamma"], row["end_time"], row["box"])
    # At t = 1e-12 no wave has gone further than about 1e-10 from x0, so 1e-6
    # either side of it, and the window's ends, hold the two states exactly.
    x0 = row["x0"]
    lo, hi = declared["window"]
    x = np.array([lo, x0 - 1e-6, x0 + 1e-6, hi])
    solution = sphpy.exact.solution(scene, x, 1e-12)
    for side, points in (("left", slice(0, 2)), ("right", slice(2, 4))):
        for field in ("rho", "v", "P"):
            assert np.all(getattr(solution, field)[points] == row[f"{field}_{side}"]), \
                f"{scene}: {field} {side}"
