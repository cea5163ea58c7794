"""The pictures' geometry: sizes, scales, tick values and labels, and points, in pixels.

``templates/_charts.html`` draws each picture as inline SVG from what is here: every
coordinate in pixels from the picture's top left corner, each tick where it falls with its
label, and each curve's points written out to one decimal. Inline SVG rather than a
plotting library's images: the page's stylesheet (``static/app.css``) styles the pictures
for screen and print, their titles and descriptions reach a screen reader, and nothing is
fetched besides the page. The pictures read in greyscale: line styles and markers, not
colour, tell the curves apart, and every axis carries its unit.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from app.contract.estimate import EstimateResponse
from estimator.estimate.profile import PostureGeometry, Profile
from estimator.estimate.rating import Rating


@dataclass(frozen=True)
class Box:
    """A rectangle: its top left corner and its size. [px]"""

    x: float
    y: float
    width: float
    height: float

    @property
    def right(self) -> float:
        """Return the x of the right edge. [px]"""
        return self.x + self.width

    @property
    def bottom(self) -> float:
        """Return the y of the bottom edge. [px]"""
        return self.y + self.height


@dataclass(frozen=True)
class Tick:
    """A tick of an axis: where it falls along the axis [px], and its label."""

    at: float
    label: str


def _ticks(lo: float, hi: float, count: int = 5) -> list[float]:
    """Return round tick values spanning [lo, hi]."""
    raw = (hi - lo if hi > lo else 1.0) / count
    step = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 2.5, 5, 10):
        if raw <= m * step:
            step *= m
            break
    first = math.ceil(lo / step - 1e-9) * step
    return [first + i * step for i in range(int((hi - first) / step + 1e-9) + 1)]


def _label(x: float) -> str:
    return f"{x:g}" if abs(x) >= 1 or x == 0 else f"{x:.2g}"


def _points(points: Iterable[tuple[float, float]]) -> str:
    """Return points as a polyline lists them: ``x,y x,y ...``, to one decimal. [px]"""
    return " ".join(f"{x:.1f},{y:.1f}" for x, y in points)


def _path(points: Iterable[tuple[float, float]]) -> str:
    """Return points as the path data of a line through them: ``Mx,y Lx,y ...``. [px]"""
    return "M" + " L".join(f"{x:.1f},{y:.1f}" for x, y in points)


@dataclass(frozen=True)
class TorquePanel:
    """One joint's panel of :class:`MomentChart`; coordinates in px."""

    joint: str  # ankle, knee or hip
    frame: Box  # the plot area
    ticks: list[Tick]  # torque, along y
    rated_nm: float  # the actuator's rated peak torque [N*m]
    rated_at: tuple[float, float]  # the y of plus and of minus the rated peak torque
    curve: str  # path data of the torque against time


@dataclass(frozen=True)
class MomentChart:
    """Each actuator's torque over the sit-to-stand: a panel per joint over one time axis; in px."""

    width: int
    height: int
    panels: list[TorquePanel]  # ankle, knee and hip, top to bottom
    seat_off_at: float  # the x of seat-off
    time_ticks: list[Tick]  # along x, below the last panel


def moment_chart(response: EstimateResponse, profile: Profile, rating: Rating) -> MomentChart:
    """Return the chart of each actuator's torque over the sit-to-stand, its rating and seat-off.

    Torque is the joint moment of ``profile`` (the response's sampled sit-to-stand, as arrays)
    times ``rating``'s actuator share (leg share x assist: what one actuator supplies), signed
    as docs/design/physics.md.
    """
    width, panel, left, right, top, gap = 640, 150, 64, 16, 12, 34
    t_end = float(profile.time_s[-1])
    factor = rating.actuator_share

    def x_of(x: float) -> float:
        return left + (x / t_end) * (width - left - right)

    panels = []
    for row, name in enumerate(("ankle", "knee", "hip")):
        rated = getattr(response.joints, name).rated_peak_torque_nm
        moment = profile.moment_nm[:, row]
        known = ~np.isnan(moment)  # NaN: not loaded then (ankle and knee in phase 1)
        times, torques = profile.time_s[known], moment[known] * factor
        top_value, bottom_value = max(float(torques.max()), rated), min(float(torques.min()), -rated)
        pad = 0.08 * ((top_value - bottom_value) or 1.0)
        lo, hi = bottom_value - pad, top_value + pad
        frame = Box(left, top + row * (panel + gap), width - left - right, panel)

        def y_of(v: float, y0: float = frame.y, lo: float = lo, hi: float = hi) -> float:
            return y0 + panel - (v - lo) / (hi - lo) * panel

        xs = left + (times / t_end) * (width - left - right)  # x_of and y_of, elementwise
        ys = frame.y + panel - (torques - lo) / (hi - lo) * panel
        panels.append(
            TorquePanel(
                joint=name,
                frame=frame,
                ticks=[Tick(y_of(tick), _label(tick)) for tick in _ticks(lo, hi, 4)],
                rated_nm=rated,
                rated_at=(y_of(rated), y_of(-rated)),
                curve=_path(zip(xs.tolist(), ys.tolist(), strict=True)),
            )
        )
    return MomentChart(
        width=width,
        height=top + 3 * (panel + gap) + 20,  # room below the axis title at twice its size
        panels=panels,
        seat_off_at=x_of(response.model.phase1_duration_s),
        time_ticks=[Tick(x_of(tick), _label(tick)) for tick in _ticks(0.0, t_end, 6)],
    )


@dataclass(frozen=True)
class Pose:
    """One posture of :class:`PostureFigure`, on its own foot in its own cell; in px."""

    name: str  # seated, seat_off or standing
    left: float  # the x of the cell's left edge
    foot: str  # points of the foot: heel, ankle, toe, heel
    chair: Box | None  # the seat, under a seated posture
    body: str  # points of the limbs, from the ankle up
    joints: list[tuple[float, float]]  # ankle, knee and hip
    com: tuple[float, float]  # the centre of mass
    cop: tuple[float, float] | None  # the centre of pressure, when the feet carry the body still


@dataclass(frozen=True)
class CopScale:
    """Where the centre of pressure travels during the rise against the foot, zoomed; in px."""

    y: float  # the scale's line
    left: float  # its left end
    heel_at: float  # the x of the heel, the toe tip and the ankle
    toe_at: float
    ankle_at: float
    low_at: float  # the x of the centre of pressure's rearmost and foremost points
    high_at: float
    ticks: list[Tick]  # in cm from the ankle, along x


@dataclass(frozen=True)
class PostureFigure:
    """The seated, seat-off and standing postures at the patient's proportions; in px."""

    width: int
    height: int
    cell_width: int  # each posture's share of the width
    floor_at: int  # the y of the floor
    poses: list[Pose]  # seated, seat-off and standing, left to right
    cop_scale: CopScale | None  # when the centre of pressure's travel is known


def posture_figure(
    geometry: dict[str, PostureGeometry],
    heel_m: float,
    toe_m: float,
    cop_range: tuple[float | None, float | None],
) -> PostureFigure:
    """Return the figure of the three postures, each on its foot (heel to toe, in m).

    Each posture has its centre of mass and, when the feet carry the body still, its centre
    of pressure; below them, the scale of where the centre of pressure travels during the
    rise (``cop_range``, rearmost and foremost, m from the ankle).
    """
    cell, base = 220, 200
    scale = (base - 14.0) / max(float(g.points[:, 1].max()) for g in geometry.values())  # px per m
    width = 3 * cell
    poses = []
    for i, key in enumerate(("seated", "seat_off", "standing")):
        g = geometry[key]
        ox = i * cell + cell * 0.55

        def px(x: float, z: float, ox: float = ox) -> tuple[float, float]:
            return ox + x * scale, base - z * scale

        points = g.points.tolist()  # floats: the drawing's arithmetic is scalar
        body = [px(x, z) for x, z in points]
        chair = None
        if g.seat_height_m is not None:
            hip_x = points[2][0]
            (x0, y0), (x1, _) = px(hip_x - 0.25, g.seat_height_m), px(hip_x + 0.25, g.seat_height_m)
            chair = Box(x0, y0, x1 - x0, base - y0)
        poses.append(
            Pose(
                name=key,
                left=i * cell,
                foot=_points([px(heel_m, 0.0), body[0], px(toe_m, 0.0), px(heel_m, 0.0)]),
                chair=chair,
                body=_points(body),
                joints=body[:3],
                com=px(*g.com.tolist()),
                cop=None if g.cop_m is None else px(g.cop_m, 0.0),
            )
        )
    lo, hi = cop_range
    return PostureFigure(
        width=width,
        height=base + 168,  # the scale and its two-line caption, room for labels at twice their size
        cell_width=cell,
        floor_at=base,
        poses=poses,
        cop_scale=None if lo is None or hi is None else _cop_scale(width, base + 74, heel_m, toe_m, lo, hi),
    )


def _cop_scale(width: float, y: float, heel: float, toe: float, lo: float, hi: float) -> CopScale:
    """Return the scale at ``y`` [px] of the foot (``heel``, ``toe``) and the CoP's ``lo``, ``hi``. [m]"""
    x_min, x_max = min(heel, lo) - 0.02, max(toe, hi) + 0.02
    left, right = 110.0, width - 30.0  # room for "CoP [cm]" at twice its size

    def x_of(x: float) -> float:
        return left + (x - x_min) / (x_max - x_min) * (right - left)

    return CopScale(
        y=y,
        left=left,
        heel_at=x_of(heel),
        toe_at=x_of(toe),
        ankle_at=x_of(0.0),
        low_at=x_of(lo),
        high_at=x_of(hi),
        ticks=[Tick(x_of(tick / 100), _label(tick)) for tick in _ticks(x_min * 100, x_max * 100, 8)],
    )


@dataclass(frozen=True)
class AnglePanel:
    """One joint's panel of :class:`AngleChart`; coordinates in px."""

    joint: str  # ankle, knee or hip
    frame: Box  # the plot area
    ticks: list[Tick]  # angle, along y
    modelled: str  # points of the modelled and of the recorded angle against time
    recorded: str


@dataclass(frozen=True)
class AngleChart:
    """Each joint's recorded angle over the modelled one: a panel per joint, one time axis; in px."""

    width: int
    height: int
    panels: list[AnglePanel]  # ankle, knee and hip, top to bottom
    time_ticks: list[Tick]  # along x, below the last panel


def angle_chart(
    recorded_t: Sequence[float],
    recorded: dict[str, Sequence[float]],
    modelled_t: Sequence[float],
    modelled: dict[str, Sequence[float]],
) -> AngleChart:
    """Return the chart of each joint angle [deg], recorded and modelled, against time [s]."""
    # The right margin keeps the last time tick's label inside at twice its size.
    width, panel, left, right, top, gap = 640, 110, 64, 30, 12, 30
    t_end = max(recorded_t[-1], modelled_t[-1])

    def x_of(x: float) -> float:
        return left + (x / t_end) * (width - left - right)

    panels = []
    for row, name in enumerate(("ankle", "knee", "hip")):
        values = list(recorded[name]) + list(modelled[name])
        pad = 0.08 * ((max(values) - min(values)) or 1.0)
        lo, hi = min(values) - pad, max(values) + pad
        frame = Box(left, top + row * (panel + gap), width - left - right, panel)

        def y_of(v: float, y0: float = frame.y, lo: float = lo, hi: float = hi) -> float:
            return y0 + panel - (v - lo) / (hi - lo) * panel

        panels.append(
            AnglePanel(
                joint=name,
                frame=frame,
                ticks=[Tick(y_of(tick), _label(tick)) for tick in _ticks(lo, hi, 3)],
                modelled=_points((x_of(t), y_of(v)) for t, v in zip(modelled_t, modelled[name], strict=True)),
                recorded=_points((x_of(t), y_of(v)) for t, v in zip(recorded_t, recorded[name], strict=True)),
            )
        )
    return AngleChart(
        width=width,
        height=top + 3 * (panel + gap) + 24,  # room below the axis title at twice its size
        panels=panels,
        time_ticks=[Tick(x_of(tick), _label(tick)) for tick in _ticks(0.0, t_end, 6)],
    )


@dataclass(frozen=True)
class LimitPanel:
    """One joint's panel of :class:`LimitChart`; coordinates in px."""

    joint: str  # ankle, knee or hip
    frame: Box  # the plot area
    ticks: list[Tick]  # torque, along y
    torque: str  # points of |actuator torque| against time
    limit: str  # points of the limit it was held to


@dataclass(frozen=True)
class LimitChart:
    """Each actuator's simulated torque against its limit: a panel per joint, one time axis; in px."""

    width: int
    height: int
    panels: list[LimitPanel]  # ankle, knee and hip, top to bottom
    seat_off_at: float  # the x of seat-off and of the start of the hold
    hold_at: float
    time_ticks: list[Tick]  # along x, below the last panel


def limit_chart(
    time_s: Sequence[float],
    torque: dict[str, Sequence[float | None]],
    limit: dict[str, Sequence[float | None]],
    seat_off_s: float,
    hold_s: float,
) -> LimitChart:
    """Return the chart of each actuator's |torque| and its limit [N*m] against time [s].

    ``None`` (a joint the seat holds) leaves the point out.
    """
    # The right margin keeps the last time tick's label inside at twice its size.
    width, panel, left, right, top, gap = 640, 110, 64, 30, 12, 30
    t_end = float(time_s[-1]) or 1.0

    def x_of(x: float) -> float:
        return left + (x / t_end) * (width - left - right)

    panels = []
    for row, name in enumerate(("ankle", "knee", "hip")):
        pairs = [
            (t, abs(a), b)
            for t, a, b in zip(time_s, torque[name], limit[name], strict=True)
            if a is not None and b is not None and math.isfinite(b)
        ]
        hi = max([abs(a) for _, a, _ in pairs] + [b for _, _, b in pairs] + [1e-9]) * 1.08
        frame = Box(left, top + row * (panel + gap), width - left - right, panel)

        def y_of(v: float, y0: float = frame.y, hi: float = hi) -> float:
            return y0 + panel - min(v, hi) / hi * panel

        panels.append(
            LimitPanel(
                joint=name,
                frame=frame,
                ticks=[Tick(y_of(tick), _label(tick)) for tick in _ticks(0.0, hi, 3)],
                torque=_points((x_of(t), y_of(a)) for t, a, _ in pairs),
                limit=_points((x_of(t), y_of(b)) for t, _, b in pairs),
            )
        )
    return LimitChart(
        width=width,
        height=top + 3 * (panel + gap) + 24,  # room below the axis title at twice its size
        panels=panels,
        seat_off_at=x_of(seat_off_s),
        hold_at=x_of(hold_s),
        time_ticks=[Tick(x_of(tick), _label(tick)) for tick in _ticks(0.0, t_end, 6)],
    )
