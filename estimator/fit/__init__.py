"""The fit of a stored device to a patient: its checks, its limits, the settings to program.

- :mod:`~estimator.fit.profile`: a device profile, the device and its actuators per joint.
- :mod:`~estimator.fit.loads`: one actuator's loads at many paces or any assist, as arrays.
- :mod:`~estimator.fit.intervals`: their exact inversions, intervals and roots.
"""

from estimator.fit.profile import DeviceProfile, JointActuators

__all__ = ["DeviceProfile", "JointActuators"]
