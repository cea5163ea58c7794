"""The sizing pages' pictures: ratings along a sweep, and over a population's masses and heights.

Drawn by ``templates/_charts.html`` as :mod:`app.web.charts` describes; these use its boxes,
ticks and points.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from app.web.charts import Box, Tick, _label, _points, _ticks


@dataclass(frozen=True)
class SweepChart:
    """Each joint's rated torque per actuator against one measure of the patient; in px."""

    width: int
    height: int
    plot: Box  # the plot area
    torque_ticks: list[Tick]  # along y
    x_ticks: list[Tick]  # of the measure swept, along x
    marker_at: float | None  # the x of the patient's own value
    curves: list[tuple[str, str]]  # per joint, its name and its curve's points


def sweep_chart(
    x: Sequence[float], series: dict[str, Sequence[float | None]], marker_x: float | None = None
) -> SweepChart:
    """Return the chart of each joint's rated torque per actuator (``series``) against ``x``.

    A joint's ``None`` (no estimate there) leaves its point out; ``marker_x`` marks the patient.
    """
    # Room for labels at twice their size (static/app.css): the torque axis's title above the
    # plot, the measure's ticks well below it, the legend beside it.
    width, height, left, right, top, bottom = 640, 340, 64, 130, 60, 72
    values = [v for s in series.values() for v in s if v is not None] or [0.0]
    lo, hi = 0.0, max(values) * 1.08 or 1.0
    x0, x1 = min(x), max(x)

    def px(v: float) -> float:
        return left + (v - x0) / ((x1 - x0) or 1.0) * (width - left - right)

    def py(v: float) -> float:
        return top + (hi - v) / (hi - lo) * (height - top - bottom)

    return SweepChart(
        width=width,
        height=height,
        plot=Box(left, top, width - left - right, height - top - bottom),
        torque_ticks=[Tick(py(tick), _label(tick)) for tick in _ticks(lo, hi, 5)],
        x_ticks=[Tick(px(tick), _label(round(tick, 6))) for tick in _ticks(x0, x1, 6)],
        marker_at=None if marker_x is None else px(marker_x),
        curves=[
            (name, _points((px(a), py(b)) for a, b in zip(x, ys, strict=True) if b is not None))
            for name, ys in series.items()
        ],
    )


@dataclass(frozen=True)
class Heatmap:
    """Rated torque per actuator over body mass (up) and height (across) in greys; in px."""

    width: int
    height: int
    plot: Box  # the plot area
    cells: list[tuple[Box, int]]  # each grid point's cell and grey level (0-255, darker: more torque)
    height_ticks: list[Tick]  # along x
    mass_ticks: list[Tick]  # along y
    legend: list[tuple[Box, int]]  # the grey scale's steps, lightest at the bottom
    low_nm: float  # the torque of the lightest and of the darkest grey [N*m]
    high_nm: float
    limit: str  # points of the heaviest patient a motor covers, per height; empty if none


def heatmap(
    masses: Sequence[float],
    heights: Sequence[float],
    values: Sequence[Sequence[float]],
    limit: Sequence[float | None] | None = None,
) -> Heatmap:
    """Return the map of ``values[mass][height]`` [N*m] over ``masses`` [kg] and ``heights`` [m].

    ``limit`` (per height, kg) draws the heaviest patient a given motor covers.
    """
    # Room for labels at twice their size, as for the sweep: the mass axis's title above the plot.
    width, height, left, right, top, bottom = 440, 360, 58, 120, 60, 72
    n_m, n_h = len(masses), len(heights)
    flat = [v for row in values for v in row]
    lo, hi = min(flat), max(flat)
    cw, ch = (width - left - right) / n_h, (height - top - bottom) / n_m

    def x_of(h: float) -> float:
        return left + (h - heights[0]) / ((heights[-1] - heights[0]) or 1.0) * (width - left - right)

    def y_of(m: float) -> float:
        return height - bottom - (m - masses[0]) / ((masses[-1] - masses[0]) or 1.0) * (height - top - bottom)

    cells = [
        (
            Box(left + k * cw, height - bottom - (i + 1) * ch, cw + 0.4, ch + 0.4),
            int(245 - 200 * ((values[i][k] - lo) / ((hi - lo) or 1.0))),
        )
        for i in range(n_m)
        for k in range(n_h)
    ]
    bar_x, bar_height = width - right + 18, height - top - bottom  # the legend's grey scale
    legend = [
        (
            Box(bar_x, height - bottom - (s + 1) * bar_height / 11, 14, bar_height / 11 + 0.4),
            int(245 - 200 * s / 10),
        )
        for s in range(11)
    ]
    covered = (
        []
        if limit is None
        else [(x_of(h), y_of(m)) for h, m in zip(heights, limit, strict=True) if m is not None]
    )
    return Heatmap(
        width=width,
        height=height,
        plot=Box(left, top, width - left - right, height - top - bottom),
        cells=cells,
        height_ticks=[
            Tick(x_of(tick), _label(round(tick, 4))) for tick in _ticks(heights[0], heights[-1], 5)
        ],
        mass_ticks=[Tick(y_of(tick), _label(tick)) for tick in _ticks(masses[0], masses[-1], 5)],
        legend=legend,
        low_nm=lo,
        high_nm=hi,
        limit=_points(covered),
    )
