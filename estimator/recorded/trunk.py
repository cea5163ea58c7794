"""The HAT's tilt from a bending trunk and moving arms: the direction from the hip to their mass.

The three-link model's HAT is rigid. A recorded trunk is not: with the lumbar spine flexed
the torso leans further than the pelvis, and raised arms carry mass forward. The HAT's tilt
is therefore taken as the direction from the hip joint centre to the combined centre of
mass of pelvis, torso, head and both arms, placed with the recording's angles:

- pelvis: de Leva's lower trunk (OMPH-MIDH), tilting with ``pelvis_tilt``;
- torso: middle and upper trunk (XYPH-OMPH, CERV-XYPH) and the head (VERT-CERV), hinged at
  omphalion (the lumbar joint) and tilting with ``pelvis_tilt + lumbar_extension``;
- arms: upper arm from the shoulder (at suprasternale height, as in
  :func:`estimator.body.anthropometry._de_leva_hat`), at ``arm_flex`` to the torso; forearm and
  hand at a further ``elbow_flex``. Without arm angles, the arms are folded across the
  chest as in the table HAT.

Sources: de Leva P (1996) J Biomech 29:1223-1230, Table 4 (masses and centres of mass of the
trunk's three parts; their lengths, which add up to the CERV-MIDH trunk, and whose centres
of mass reproduce that trunk's to 0.1 mm (female) and 3 mm (male)). The angles' zeros are
the OpenSim full-body model's default pose (Rajagopal et al. 2016, IEEE TBME 63:2068, the
model of Uhlrich et al. 2023's data), in which the lumbar joint sits behind the hips and the
torso's centre of mass behind the lumbar joint: the pelvis's hip-to-lumbar line, hip at
(-0.0563, -0.0785) and lumbar joint at (-0.1007, 0.0815) in the pelvis frame [m], leans back
:data:`PELVIS_AXIS_DEG`; the torso's lumbar-to-centre-of-mass line, (-0.03, 0.32) in the
torso frame, leans back :data:`TORSO_AXIS_DEG`. gait2392's hips sit 1.4 cm further forward,
which makes its pelvis line 4 deg steeper; the difference is not modelled.

Angles follow OpenSim: rotations about the lateral axis, positive turning the segment's
upward axis backward (extension). Only the sagittal plane is used; adduction and rotation
are ignored. Nothing here depends on mass or height: the direction scales out.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final

import numpy as np

from estimator.body.anthropometry import DE_LEVA_1996, DE_LEVA_SUPR_MIDH_MM, SEXES
from estimator.mechanics.dynamics import FloatArray

#: de Leva 1996, Table 4: the trunk's parts. Per sex: length [mm], mass [% body mass], CoM
#: [% length from the first endpoint]. Upper trunk CERV-XYPH, middle XYPH-OMPH, lower OMPH-MIDH.
TRUNK_PARTS: Final[Mapping[str, Mapping[str, tuple[float, float, float]]]] = {
    "female": {
        "upper_trunk": (228.0, 15.45, 50.50),
        "middle_trunk": (205.3, 14.65, 45.12),
        "lower_trunk": (181.5, 12.47, 49.20),
    },
    "male": {
        "upper_trunk": (242.1, 15.96, 50.66),
        "middle_trunk": (215.5, 16.33, 45.02),
        "lower_trunk": (145.7, 11.17, 61.15),
    },
}
#: Backward lean of the hip-to-lumbar line in the OpenSim pelvis frame (Rajagopal 2016). [deg]
PELVIS_AXIS_DEG: Final = math.degrees(math.atan2(0.1007 - 0.0563, 0.0815 + 0.0785))
#: Backward lean of the lumbar-to-torso-CoM line in the OpenSim torso frame (Rajagopal 2016). [deg]
TORSO_AXIS_DEG: Final = math.degrees(math.atan2(0.03, 0.32))


@dataclass(frozen=True)
class TrunkAngles:
    """Recorded trunk and arm angles, OpenSim's signs (extension positive), both arms averaged."""

    #: Pelvis tilt; ndarray (n,). [rad]
    pelvis_tilt: FloatArray
    #: Lumbar extension; ndarray (n,). [rad]
    lumbar_extension: FloatArray
    #: Shoulder flexion; ndarray (n,), None when the recording has no arms. [rad]
    arm_flex: FloatArray | None = None
    #: Elbow flexion; ndarray (n,), None when the recording has no arms. [rad]
    elbow_flex: FloatArray | None = None


def _up(angle: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Return the (forward, up) unit vector of a segment turned back by ``angle`` [rad]."""
    return -np.sin(angle), np.cos(angle)


def hat_tilt(angles: TrunkAngles, sex: str) -> FloatArray:
    """Return the HAT's forward tilt from vertical: hip to the mass of trunk, head and arms. [rad]

    Returns
    -------
    ndarray (n,)
        Positive when the combined centre of mass is in front of the hip.
    """
    if sex not in SEXES:
        raise ValueError(f"unknown sex {sex!r}; valid: {', '.join(SEXES)}")
    table, parts = DE_LEVA_1996[sex], TRUNK_PARTS[sex]

    def mass(pct: float) -> float:
        return pct / 100.0

    l_up, m_up, c_up = parts["upper_trunk"]
    l_mid, m_mid, c_mid = parts["middle_trunk"]
    l_low, m_low, c_low = parts["lower_trunk"]
    l_head, m_head, c_head, _ = table["head"]
    l_ua, m_ua, c_ua, _ = table["upper_arm"]
    l_fa, m_fa, c_fa, _ = table["forearm"]
    l_hand, m_hand, c_hand, _ = table["hand"]

    pelvis = angles.pelvis_tilt + math.radians(PELVIS_AXIS_DEG)
    torso = angles.pelvis_tilt + angles.lumbar_extension + math.radians(TORSO_AXIS_DEG)
    px, pz = _up(pelvis)
    tx, tz = _up(torso)
    # Positions in mm of a body with de Leva's reference stature, from the hip (MIDH).
    lumbar_x, lumbar_z = l_low * px, l_low * pz
    points = [  # (mass fraction, forward, up)
        (mass(m_low), (1.0 - c_low / 100.0) * l_low * px, (1.0 - c_low / 100.0) * l_low * pz),
    ]
    for m, along in (
        (m_mid, (1.0 - c_mid / 100.0) * l_mid),
        (m_up, l_mid + (1.0 - c_up / 100.0) * l_up),
        (m_head, l_mid + l_up + (1.0 - c_head / 100.0) * l_head),
    ):
        points.append((mass(m), lumbar_x + along * tx, lumbar_z + along * tz))
    shoulder = DE_LEVA_SUPR_MIDH_MM[sex] - l_low
    sx, sz = lumbar_x + shoulder * tx, lumbar_z + shoulder * tz
    if angles.arm_flex is None:
        # Folded across the chest: upper arms hanging, forearms and hands at elbow height.
        points.append((2.0 * mass(m_ua), sx - c_ua / 100.0 * l_ua * tx, sz - c_ua / 100.0 * l_ua * tz))
        points.append((2.0 * mass(m_fa + m_hand), sx - l_ua * tx, sz - l_ua * tz))
    else:
        # The upper arm hangs down its segment's axis; flexion swings it forward and up.
        ux, uz = _up(torso + angles.arm_flex)
        ex, ez = sx - l_ua * ux, sz - l_ua * uz
        fx, fz = _up(torso + angles.arm_flex + (0.0 if angles.elbow_flex is None else angles.elbow_flex))
        points.append((2.0 * mass(m_ua), sx - c_ua / 100.0 * l_ua * ux, sz - c_ua / 100.0 * l_ua * uz))
        points.append((2.0 * mass(m_fa), ex - c_fa / 100.0 * l_fa * fx, ez - c_fa / 100.0 * l_fa * fz))
        hand = l_fa + c_hand / 100.0 * l_hand
        points.append((2.0 * mass(m_hand), ex - hand * fx, ez - hand * fz))
    total = sum(m for m, _, _ in points)
    x = sum(m * x for m, x, _ in points) / total
    z = sum(m * z for m, _, z in points) / total
    return np.asarray(np.arctan2(x, z), dtype=float)
