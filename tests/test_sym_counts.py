"""Operation counts (slide "Effort de calcul")."""

import sympy as sp

from rotkit.sym import (
    OpCount,
    cost_matrix_rotate_vector,
    cost_quaternion_rotate_vector,
    cost_quaternion_to_matrix,
    cost_table,
    count_ops,
)

x, y, z = sp.symbols("x y z")


def test_cost_table_27_18_16_12():
    table = cost_table()
    assert table["matrices"] == OpCount(27, 18, 45)
    assert table["quaternions"] == OpCount(16, 12, 28)


def test_cost_rotate_vector():
    assert cost_matrix_rotate_vector() == OpCount(9, 6, 15)
    first, second, total = cost_quaternion_rotate_vector()
    assert first == OpCount(12, 8, 20)
    assert second == OpCount(12, 9, 21)
    assert total == OpCount(24, 17, 41)
    assert total.total > cost_matrix_rotate_vector().total  # "il faut utiliser les matrices"


def test_cost_quaternion_to_matrix_is_counted():
    slide, derived = cost_quaternion_to_matrix()
    assert slide.mul > 0 and derived.mul > 0


def test_count_rules():
    assert count_ops(x - y) == OpCount(0, 1, 1)  # a subtraction is an addition
    assert count_ops(-x * y) == OpCount(1, 0, 1)  # a sign is free
    assert count_ops(x * y - y * z - x * z) == OpCount(3, 2, 5)
    assert count_ops(2 * x * y) == OpCount(2, 0, 2)  # coefficients count by default
    assert count_ops(2 * x * y, coefficients=False) == OpCount(1, 0, 1)
    assert count_ops(x**3) == OpCount(2, 0, 2)
    assert count_ops(x / y) == OpCount(1, 0, 1)
    assert count_ops(1 / (x + y)) == OpCount(1, 1, 2)
    assert count_ops(sp.sqrt(x + y)) == OpCount(0, 1, 1)  # functions are not counted
    assert count_ops(x) == OpCount(0, 0, 0)
    assert count_ops(sp.Matrix([x * y, x + y])) == OpCount(1, 1, 2)
