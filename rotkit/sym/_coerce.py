"""Turn what a caller passes (lists, tuples, NumPy arrays, SymPy matrices) into SymPy objects."""

import sympy as sp


def as_column(values, length):
    """Return ``values`` as a ``length`` x 1 SymPy column matrix."""
    column = sp.Matrix(values)
    if column.shape == (1, length):
        column = column.T
    if column.shape != (length, 1):
        raise ValueError(f"expected {length} components, got shape {column.shape}")
    return column


def as_square(values, size):
    """Return ``values`` as a ``size`` x ``size`` SymPy matrix."""
    matrix = sp.Matrix(values)
    if matrix.shape != (size, size):
        raise ValueError(f"expected a {size}x{size} matrix, got shape {matrix.shape}")
    return matrix
