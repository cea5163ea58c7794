"""The charts' SVG path text is exactly what a per-number ``%.1f`` format writes."""

from __future__ import annotations

import numpy as np
import pytest

from app.charts import _paths_data


def _path_data(xs: np.ndarray, ys: np.ndarray) -> str:
    return _paths_data([(xs, ys)])[0]


def _formatted(xs: np.ndarray, ys: np.ndarray) -> str:
    flat = np.column_stack([xs, ys]).ravel().tolist()
    return ("M%.1f,%.1f" + " L%.1f,%.1f" * (len(flat) // 2 - 1)) % tuple(flat)


@pytest.mark.parametrize("seed", range(20))
def test_path_text_equals_the_format_call(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    scale = 10.0 ** rng.uniform(-2, 5.9)
    xs, ys = rng.uniform(0, scale, n), rng.uniform(0, scale, n)
    ys[: n // 4] = np.round(ys[: n // 4], 1)  # exact tenths
    ys[n // 4 : n // 3] = np.round(ys[n // 4 : n // 3], 2) + 0.05  # on and about the ties
    xs[: n // 5] = 0.0
    xs[n // 5 : n // 4] = np.round(xs[n // 5 : n // 4])  # whole numbers, 10, 100, ... among them
    xs[n // 4 : n // 3] = np.arange(n // 3 - n // 4) * 0.25  # exact binary ties: 0.25, 0.75, ...
    assert _path_data(xs, ys) == _formatted(xs, ys)


def test_ties_round_as_the_format_call_does() -> None:
    xs = np.array([0.25, 0.35, 0.45, 66.25, 68.75, 2.5, 1.05, 0.15])  # 0.35: 0.34999999999999997
    ys = xs[::-1] + 100.0
    assert _path_data(xs, ys) == _formatted(xs, ys)


def test_coordinates_either_side_of_1000() -> None:
    xs = np.array([0.0, 9.96, 10.0, 99.9, 100.0, 999.0, 1000.0, 99999.9, 100000.0, 999999.9])
    ys = xs[::-1].copy()
    assert _path_data(xs, ys) == _formatted(xs, ys)


@pytest.mark.parametrize(
    ("xs", "ys"),
    [
        ([0.0, 1.0], [-0.0, 2.0]),  # negative zero
        ([-3.25, 1.0], [4.0, -0.04]),  # negative values
        ([1.0, 2.0], [3.0, 2.5e7]),  # too large for the digits
    ],
)
def test_unusual_coordinates_fall_back_to_the_format_call(xs: list[float], ys: list[float]) -> None:
    x, y = np.array(xs), np.array(ys)
    assert _path_data(x, y) == _formatted(x, y)


def test_curves_written_together_equal_each_written_alone() -> None:
    rng = np.random.default_rng(7)
    curves = [(rng.uniform(0, 640, n), rng.uniform(0, 560, n)) for n in (257, 1, 40, 3)]
    assert _paths_data(curves) == [_formatted(xs, ys) for xs, ys in curves]
    # One curve that needs the format call sends them all through it, with the same text.
    curves.append((np.array([-1.0, 2.0]), np.array([3.0, 4.0])))
    assert _paths_data(curves) == [_formatted(xs, ys) for xs, ys in curves]
