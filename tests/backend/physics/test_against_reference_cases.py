"""The 30 reference cases of PHYSICS.md §10 (independent implementation, 1000 km orbit).

The CSV is a copy of ``shared/reference/stability_cases.csv`` kept in ``data/`` (see its
README). An empty cell is an undefined quantity: NaN in our API.

The file prints the inertias to 8 significant digits (``79656044``, ``1.8095238``) but its
ratios and frequencies were computed from the unrounded values, so for the random cases they
differ from the ratios of the printed inertias by up to ~2e-8. Each reference value is
therefore checked against the range our code gives over the *rounding box* of the printed
inertias (every I ± half a unit in its 8th significant digit), widened by the stated
tolerance: 1e-8 for the ratios, 1e-8 relative for the frequencies, 1e-6 relative for the rate
limits in deg/s. Flags and region are checked at the printed values.
"""

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from orbitwright.physics.orbit import CircularOrbit
from orbitwright.physics.stability import REGION_NAMES, Assessment, Mode, Region, assess

CSV = Path(__file__).parent / "data" / "stability_cases.csv"
ROWS = list(csv.DictReader(CSV.open(newline="", encoding="utf-8")))
OMEGA = CircularOrbit(altitude_m=1000e3).rate_rad_s
ROLL_YAW = int(Mode.ROLL_YAW_DIVERGENT) | int(Mode.ROLL_YAW_OSCILLATORY)


def cell(row: dict[str, str], key: str) -> float:
    """A numeric cell; empty means undefined (NaN)."""
    return math.nan if row[key].strip() == "" else float(row[key])


def test_the_reference_file_holds_thirty_cases_of_every_region() -> None:
    assert len(ROWS) == 30
    assert {r["region"] for r in ROWS} == {"lagrange", "debra_delp", "unstable"}


def moments(row: dict[str, str]) -> np.ndarray:
    return np.array([cell(row, "Ix_kg_m2"), cell(row, "Iy_kg_m2"), cell(row, "Iz_kg_m2")])


def half_unit_of_8th_digit(x: np.ndarray) -> np.ndarray:
    return np.asarray(0.5 * 10.0 ** (np.floor(np.log10(np.abs(x))) - 7))


CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])


@pytest.fixture(scope="module")
def assessment() -> Assessment:
    """The code's assessment of diag(Ix, Iy, Iz) at the printed values, 1000 km."""
    return assess(np.array([np.diag(moments(r)) for r in ROWS]), OMEGA)


@pytest.fixture(scope="module")
def box_assessment() -> Assessment:
    """The same at the 8 corners of every row's rounding box (row-major: 8 per row)."""
    j = [np.diag(moments(r) + c * half_unit_of_8th_digit(moments(r)))
         for r in ROWS for c in CORNERS]
    return assess(np.array(j), OMEGA)


def assert_in_box(centre: float, corners: np.ndarray, expected: float, abs_tol: float,
                  name: str) -> None:
    values = np.append(corners, centre)
    lo, hi = float(np.min(values)), float(np.max(values))
    assert lo - abs_tol <= expected <= hi + abs_tol, (name, centre, lo, hi, expected)


CASES = pytest.mark.parametrize("i", range(len(ROWS)), ids=[f"case{i + 1}" for i in
                                                             range(len(ROWS))])


@CASES
def test_moment_of_inertia_ratios_match_to_1e_8(i: int, assessment: Assessment,
                                               box_assessment: Assessment) -> None:
    row = ROWS[i]
    box = slice(8 * i, 8 * i + 8)
    for name in ("k_roll", "k_pitch", "k_yaw"):
        centre = float(getattr(assessment, name)[i])
        assert_in_box(centre, getattr(box_assessment, name)[box], cell(row, name), 1e-8, name)
        # the rounding box itself is small: the printed values alone agree to 3e-8
        assert centre == pytest.approx(cell(row, name), abs=3e-8)


@CASES
def test_stability_flags_and_region_match(i: int, assessment: Assessment) -> None:
    row = ROWS[i]
    flags = int(assessment.failing_modes[i])
    assert (not flags & Mode.PITCH) == (row["pitch_stable"] == "True")
    assert (not flags & ROLL_YAW) == (row["roll_yaw_stable"] == "True")
    assert REGION_NAMES[Region(int(assessment.region[i]))] == row["region"]
    assert bool(assessment.stable[i]) == (row["region"] != "unstable")


@CASES
def test_linear_frequencies_match_or_are_both_undefined(i: int, assessment: Assessment,
                                                       box_assessment: Assessment) -> None:
    row = ROWS[i]
    box = slice(8 * i, 8 * i + 8)

    def freqs(a: Assessment, sel: int | slice) -> np.ndarray:
        return np.column_stack([np.atleast_1d(a.pitch_frequency_rad_s[sel]),
                                np.atleast_2d(a.roll_yaw_frequencies_rad_s[sel])])

    got, corners = freqs(assessment, i)[0], freqs(box_assessment, box)
    keys = ["w_pitch_rad_s", "w_roll_yaw_1_rad_s", "w_roll_yaw_2_rad_s"]
    for k, key in enumerate(keys):
        expected = cell(row, key)
        if math.isnan(expected):
            assert math.isnan(got[k]), key
        else:
            assert_in_box(float(got[k]), corners[:, k], expected, 1e-8 * expected, key)


@CASES
def test_rate_limits_in_deg_s_match_to_1e_6_relative(i: int, assessment: Assessment) -> None:
    row = ROWS[i]
    got = np.degrees(assessment.rate_limits_rad_s[i])
    keys = ["rate_limit_roll_deg_s", "rate_limit_pitch_deg_s", "rate_limit_yaw_deg_s"]
    for value, key in zip(got, keys, strict=True):
        expected = cell(row, key)
        if expected == 0.0:
            assert value == 0.0, key
        else:
            assert value == pytest.approx(expected, rel=1e-6), key
