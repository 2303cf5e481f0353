"""Elementary rotations about x, y, z, derived from the angles between axes (slide "Calcul de
la matrice de rotation autour de l'axe Z", Exercice 3.1).

Frame {2} is frame {1} turned by the angle φ about one of its axes (active rotation,
right-hand rule: counter-clockwise seen from the tip of the axis is positive). Each entry of
the direction cosine matrix R[i, j] = (basis j of {2}) · (basis i of {1}) is a dot product of
unit vectors, u·v = |u||v| cos(u, v) = cos(u, v), so R is the cosine of a table of angles.

For the rotation about an axis k, with (k, a, b) a cyclic order of (x, y, z) (that is
(z, x, y), (x, y, z) or (y, z, x)): a2 lies in the a1-b1 plane at φ from a1 towards b1, so it
makes φ with a1 and π/2 − φ with b1; b2 makes π/2 + φ with a1 and φ with b1; k2 = k1; every
other pair is perpendicular (π/2). The angles are written as functions of φ valid for
0 ≤ φ ≤ π/2 (where they are the geometric angles); the cosines then hold for every φ.
"""

import sympy as sp

from rotkit.elementary import axis_index


def angle_table(axis, phi):
    """3x3 matrix of angles, entry (i, j) = angle(basis j of {2}, basis i of {1}).

    ``axis`` is "x", "y" or "z"; ``phi`` a SymPy symbol or any expression (numbers too).
    """
    phi = sp.sympify(phi)
    k = axis_index(axis)
    a, b = (k + 1) % 3, (k + 2) % 3
    half_pi = sp.pi / 2
    angles = sp.Matrix(3, 3, [half_pi] * 9)
    angles[k, k] = sp.Integer(0)
    angles[a, a] = phi  # a2 with a1
    angles[b, a] = half_pi - phi  # a2 with b1
    angles[a, b] = half_pi + phi  # b2 with a1
    angles[b, b] = phi  # b2 with b1
    return angles


def rotation_from_angles(angles):
    """R[i, j] = |u||v| cos(u, v) = cos(angle (i, j)) for unit basis vectors (3x3)."""
    return sp.Matrix(angles).applyfunc(sp.cos)


def rot_x(phi):
    """R_x(φ) = [[1, 0, 0], [0, c, −s], [0, s, c]], active, derived from the angle table."""
    return rotation_from_angles(angle_table("x", phi))


def rot_y(phi):
    """R_y(φ) = [[c, 0, s], [0, 1, 0], [−s, 0, c]], active, derived from the angle table."""
    return rotation_from_angles(angle_table("y", phi))


def rot_z(phi):
    """R_z(φ) = [[c, −s, 0], [s, c, 0], [0, 0, 1]], active, derived from the angle table.

    The slide prints only two rows; the third is [0, 0, 1] (docs/DESIGN.md, erratum 1).
    """
    return rotation_from_angles(angle_table("z", phi))


def rot(axis, phi):
    """The elementary rotation about ``axis`` ("x", "y" or "z") by ``phi``."""
    return rotation_from_angles(angle_table(axis, phi))
