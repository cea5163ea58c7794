"""The peaks of line families: only the instants that can lead are evaluated, nothing else changes."""

from __future__ import annotations

import numpy as np
import pytest

from estimator.estimate.envelope import LAMBDA_RANGE
from estimator.mechanics.peaks import grid_peaks, leading_instants, line_peaks

LAMBDAS = np.geomspace(*LAMBDA_RANGE, 800)
S = np.linspace(0.0, 1.0, 1025)


def _grid(a: np.ndarray, b: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every instant's line at every lambda, through grid_peaks: the reference."""
    _, value, index = grid_peaks(S, a[:, None] + b[:, None] * lam[None, :])
    return value, index


FAMILIES = {
    # A smooth rise-like family whose peak instant moves with lambda, both signs.
    "smooth": (np.sin(np.pi * S) - 0.3 * S, 4.0 * np.sin(3.0 * np.pi * S) * (1.0 - S)),
    # Lines that tie exactly: two instants with the same line, and a flat stretch.
    "ties": (np.minimum(np.sin(np.pi * S), 0.8), np.where(S > 0.5, 0.0, 0.1)),
    # Nothing loaded: every instant leads, all at 0.
    "zero": (np.zeros_like(S), np.zeros_like(S)),
    # Noise: nearly every instant a different line.
    "noise": tuple(np.random.default_rng(7).normal(size=(2, len(S)))),
}


@pytest.mark.parametrize("name", FAMILIES)
def test_line_peaks_are_grid_peaks_bit_for_bit(name: str) -> None:
    a, b = FAMILIES[name]
    for lam in (LAMBDAS, LAMBDAS[::-1], np.array([0.3]), np.linspace(0.0, 2.0, 50)):
        value, index = line_peaks(a, b, lam)
        ref_value, ref_index = _grid(a, b, lam)
        assert np.array_equal(index, ref_index)
        assert np.array_equal(value, ref_value)


def test_the_leading_instants_are_few_and_hold_every_argmax() -> None:
    a, b = FAMILIES["smooth"]
    keep = leading_instants(a, b, LAMBDAS[np.r_[0:800:100, 799]])  # the range's ends among them
    _, index = _grid(a, b, LAMBDAS)
    assert set(index.tolist()) <= set(keep.tolist())
    assert len(keep) < 0.5 * len(S)  # the hull's instants, not the grid
