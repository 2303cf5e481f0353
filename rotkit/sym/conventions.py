"""Quaternion conventions of other libraries, derived (beyond the slides).

This course is Hamilton's, scalar first: i² = j² = k² = ijk = −1, so ij = k (docs/DESIGN.md).
The JPL convention (Breckenridge 1979; Trawny & Roumeliotis, "Indirect Kalman filter for 3D
attitude estimation", 2005, eqs. 1–12; Solà 2017, §3.5) writes the scalar last and takes
ij = −k (jk = −i, ki = −j): the product of the same components is then the other order,
q ⊗_JPL p = p ⊗ q (:func:`jpl_product`), and its matrix C(q) = (2q4² − 1) I − 2q4 [q]× + 2qqᵀ
(Trawny eq. 78) is Rᵀ(q), mapping global to local coordinates: for one physical attitude the
four numbers are the same, the order in which products compose is reversed.
"""

import sympy as sp

from ._coerce import as_column
from .quaternions import quat_product, quat_to_matrix_slide
from .rodrigues import skew

#: The JPL units' table: (u, v) → (sign, w) with u v = sign · w; ij = −k, jk = −i, ki = −j.
JPL_TABLE = {
    ("1", "1"): (1, "1"),
    ("1", "i"): (1, "i"),
    ("1", "j"): (1, "j"),
    ("1", "k"): (1, "k"),
    ("i", "1"): (1, "i"),
    ("j", "1"): (1, "j"),
    ("k", "1"): (1, "k"),
    ("i", "i"): (-1, "1"),
    ("j", "j"): (-1, "1"),
    ("k", "k"): (-1, "1"),
    ("i", "j"): (-1, "k"),
    ("j", "i"): (1, "k"),
    ("j", "k"): (-1, "i"),
    ("k", "j"): (1, "i"),
    ("k", "i"): (-1, "j"),
    ("i", "k"): (1, "j"),
}
UNITS = ("1", "i", "j", "k")


def jpl_product(q, p):
    """q ⊗_JPL p (4x1, components ordered (scalar, i, j, k) as in this course), expanded term
    by term with :data:`JPL_TABLE`. Equal to ``quat_product(p, q)``, Hamilton's product in
    the other order: the vector part is q0 p + p0 q − q × p, the cross product's sign flipped."""
    q, p = as_column(q, 4), as_column(p, 4)
    result = sp.zeros(4, 1)
    for a, unit_a in enumerate(UNITS):
        for b, unit_b in enumerate(UNITS):
            sign, unit = JPL_TABLE[unit_a, unit_b]
            result[UNITS.index(unit)] += sign * q[a] * p[b]
    return result.applyfunc(sp.expand)


def jpl_matrix(q):
    """Trawny & Roumeliotis' C(q) = (2q4² − 1) I − 2q4 [q]× + 2 q qᵀ (3x3), with ``q`` given
    (scalar, i, j, k): the global-to-local matrix of a JPL quaternion."""
    q = as_column(q, 4)
    w, v = q[0], q[1:, 0]
    return ((2 * w**2 - 1) * sp.eye(3) - 2 * w * skew(v) + 2 * v * v.T).applyfunc(sp.expand)


def jpl_identities(q=None, p=None):
    """The two facts a reader of JPL code needs, as expressions that must vanish (each 0 for
    every q, p; R(q) the slide's form, 2λ0² − 1 on the diagonal): ``product`` = q ⊗_JPL p − p ⊗ q
    (4x1), ``matrix`` = C(q) − R(q)ᵀ (3x3)."""
    q = sp.Matrix(sp.symbols("q_0:4", real=True)) if q is None else as_column(q, 4)
    p = sp.Matrix(sp.symbols("p_0:4", real=True)) if p is None else as_column(p, 4)
    product = (jpl_product(q, p) - quat_product(p, q)).applyfunc(sp.expand)
    matrix = (jpl_matrix(q) - quat_to_matrix_slide(q).T).applyfunc(sp.expand)
    return {"product": product, "matrix": matrix}
