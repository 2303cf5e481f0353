"""Part 3, the assignment ``kinematics`` (``solutions/kinematics/``), beyond the slides:
Euler angles and roll–pitch–yaw with gimbal lock (01-euler-angles), angular velocity, the
quaternion rate and Rodrigues as exp/log (02-angular-velocity), integration with its
drift off SO(3) (03-integration-drift), the gyro lab (04-gyro-lab: a varying body-frame ω,
the order of convergence read off the student's runs) and quaternion Exp/Log, distances
between orientations and other libraries' conventions (05-distances-and-conventions).

One module per scenario (the numbers one exercise, or several, draw), its
key beside it (``<scenario>_key.py``); :data:`SCENARIOS` lists them so that, notebook by
notebook, the exercises come in the order of the notebooks' graded cells. ``params`` are the
numbers of the notebook's worked example; each student draws their own (whole degrees, not
multiples of 45°, via :mod:`rotkit.grading.variants`), well posed by the one check of
:mod:`rotkit.grading.scenario`. Mistakes the generic checks cannot know about (ω read in the
other frame, the ½ of q̇ forgotten, the drift of one column for the drift of the determinant)
are the keys' ``Mistake`` records; messages never contain the expected answer.
"""

from rotkit.grading import registry

register = registry.registrar("kinematics")

SCENARIOS = (
    "euler_zyx",
    "euler_zyz",
    "gimbal_lock",
    "gimbal_rates",
    "lock_direction",
    "matrix_to_euler",
    "omega_fixed",
    "omega_body",
    "quat_rate",
    "so3_log",
    "drift_det",
    "quat_drift",
    "exact_step",
    "project",
    "gyro_lab",
    "quat_log_pi",
    "distance",
    "conventions",
)
