"""Frames and the direction cosine matrix (slides "Matrice des Cosinus directeurs" and
"Transformation passive").

A *frame* here is a 3x3 SymPy matrix whose **columns** are its basis vectors x, y, z, each
expressed in one common reference. The direction cosine matrix of frame {2} relative to frame
{1} is

    R[i, j] = (basis vector j of frame 2) · (basis vector i of frame 1),

so that the coordinates of one vector V in the two frames satisfy V1 = R V2. The passive
transform goes the other way: V2 = R_p V1 with R_p = Rᵀ.
"""

from dataclasses import dataclass

import sympy as sp

from ._coerce import as_square

AXES = ("x", "y", "z")


def dcm(frame1, frame2):
    """Direction cosine matrix R (3x3) with V1 = R V2 (slide "Matrice des Cosinus directeurs").

    ``frame1`` and ``frame2`` are 3x3 matrices whose columns are the basis vectors of the
    frames in a common reference. Entry (i, j) is the dot product of basis j of frame {2}
    with basis i of frame {1}: row i is "· x1", "· y1", "· z1", column j is "x2", "y2", "z2".
    """
    frame1 = as_square(frame1, 3)
    frame2 = as_square(frame2, 3)
    return sp.Matrix(3, 3, lambda i, j: frame2[:, j].dot(frame1[:, i]))


def dcm_passive(frame1, frame2):
    """Passive transform R_p (3x3) with V2 = R_p V1; R_p = dcm(frame1, frame2)ᵀ.

    Entry (i, j) is (basis i of frame 1) · (basis j of frame 2) (slide "Transformation
    passive").
    """
    frame1 = as_square(frame1, 3)
    frame2 = as_square(frame2, 3)
    return sp.Matrix(3, 3, lambda i, j: frame1[:, j].dot(frame2[:, i]))


def dot_symbol(u, v):
    """The symbolic dot product of two named basis vectors, e.g. ``dot_symbol("x2", "x1")``.

    Dot products are commutative, so the name is normalised: a frame-2 vector is written
    first, as on the slide ("x2·x1"); within a frame the order x, y, z is used.
    """
    if (u[1], AXES.index(u[0])) < (v[1], AXES.index(v[0])):
        u, v = v, u
    return sp.Symbol(f"{u}·{v}", real=True)


def dcm_symbolic():
    """R with symbolic entries "x2·x1" …, as printed on the slide (3x3)."""
    return sp.Matrix(3, 3, lambda i, j: dot_symbol(f"{AXES[j]}2", f"{AXES[i]}1"))


@dataclass
class Projection:
    """The slide's derivation of V1 = R V2, one step per field.

    ``coordinates1``, ``coordinates2``: the symbols (V_x1, V_y1, V_z1) and (V_x2, V_y2, V_z2).
    ``dotted``: for each of x1, y1, z1, the identity V = ΣV_a1 a1 = ΣV_b2 b2 dotted with it,
    as a SymPy ``Eq`` with the dot products as symbols.
    ``equations``: the same after the orthonormality of frame {1} (x1·x1 = 1, x1·y1 = 0, …):
    V_x1 = V_x2 x2·x1 + V_y2 y2·x1 + V_z2 z2·x1, and so on.
    ``matrix``: R, read off the right-hand sides.
    ``matrix_equation``: Eq(V1, R V2) as column matrices.
    """

    coordinates1: sp.Matrix
    coordinates2: sp.Matrix
    dotted: list
    equations: list
    matrix: sp.Matrix
    matrix_equation: sp.Eq


def project_onto_frame1():
    """Reproduce the slide's step from V = V_x1 x1 + … = V_x2 x2 + … to V1 = R V2."""
    v1 = sp.Matrix(sp.symbols("V_x1 V_y1 V_z1", real=True))
    v2 = sp.Matrix(sp.symbols("V_x2 V_y2 V_z2", real=True))
    names1 = [f"{a}1" for a in AXES]
    names2 = [f"{a}2" for a in AXES]
    orthonormal = {dot_symbol(a, b): sp.Integer(1 if a == b else 0) for a in names1 for b in names1}
    dotted, equations = [], []
    for target in names1:
        lhs = sum(v1[k] * dot_symbol(names1[k], target) for k in range(3))
        rhs = sum(v2[k] * dot_symbol(names2[k], target) for k in range(3))
        dotted.append(sp.Eq(lhs, rhs, evaluate=False))
        equations.append(sp.Eq(lhs.xreplace(orthonormal), rhs))
    matrix = sp.Matrix([[eq.rhs.coeff(v2[k]) for k in range(3)] for eq in equations])
    return Projection(
        coordinates1=v1,
        coordinates2=v2,
        dotted=dotted,
        equations=equations,
        matrix=matrix,
        matrix_equation=sp.Eq(v1, sp.MatMul(matrix, v2), evaluate=False),
    )
