"""The UR5e's standard DH table: the arm's kinematic description, used by the model builder
(``ur5e.py``) and the closed-form IK (``robot/ur5e_ik.py``).

Universal Robots' published UR5e parameters; the second paper's table (seed
001) with one correction::

    joint   a (m)      d (m)     alpha (rad)
    1       0          0.1625    pi/2
    2      -0.425      0         0
    3      -0.3922     0         0
    4       0          0.1333    pi/2
    5       0          0.0997   -pi/2     <- the paper prints +pi/2
    6       0          0.0996    0

Why alpha5 = -pi/2: with it, the zero pose puts the flange at
(-0.8172, -0.2329, 0.0628) pointing along -y, the zero pose Universal Robots
publish (wrist 3 points away from the arm). With +pi/2 the flange would sit at
y = -0.0337 pointing back along +y into the wrist-1 link, which is not the
real arm; ``tests/test_robot_models.py`` checks both facts.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

D1, A2, A3, D4, D5, D6 = 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996
DH_A = np.array([0.0, A2, A3, 0.0, 0.0, 0.0])
DH_D = np.array([D1, 0.0, 0.0, D4, D5, D6])
DH_ALPHA = np.array([np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0])
# The table exactly as the paper prints it (alpha5 = +pi/2), kept for the test that shows why it is wrong.
PAPER_DH_ALPHA = np.array([np.pi / 2, 0.0, 0.0, np.pi / 2, np.pi / 2, 0.0])


def dh_transform(theta: float, d: float, a: float, alpha: float) -> NDArray[np.float64]:
    """Standard DH: RotZ(theta) TransZ(d) TransX(a) RotX(alpha)."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
