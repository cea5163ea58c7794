"""The fit of a stored device to a patient: its checks, its limits, the settings to program.

- :mod:`~estimator.fit.profile`: a device profile, the device and its actuators per joint.
- :mod:`~estimator.fit.fitting`: :func:`fit`, the profile on one patient, and its answer.
- :mod:`~estimator.fit.limits`: the fastest pace the device delivers, the largest assist.
- :mod:`~estimator.fit.heaviest`: the heaviest patient it covers.
- :mod:`~estimator.fit.loads`: one actuator's loads at many paces or any assist, as arrays.
- :mod:`~estimator.fit.intervals`: their exact inversions, intervals and roots.
- :mod:`~estimator.fit.setpoints`: the planned rise at the controller's rate.
"""

# Fitting a profile, and its answer
from estimator.fit.fitting import SETTINGS_STEP_S, Fit, JointFit, Settings, fit

# Its limits
from estimator.fit.heaviest import MASS_RANGE_KG, MASS_STEP_KG
from estimator.fit.limits import PACE_TOLERANCE_S, FastestPace

# The profile
from estimator.fit.profile import DeviceProfile, JointActuators

# The controller's plan
from estimator.fit.setpoints import Setpoints, setpoints

__all__ = [
    "MASS_RANGE_KG",
    "MASS_STEP_KG",
    "PACE_TOLERANCE_S",
    "SETTINGS_STEP_S",
    "DeviceProfile",
    "FastestPace",
    "Fit",
    "JointActuators",
    "JointFit",
    "Setpoints",
    "Settings",
    "fit",
    "setpoints",
]
