"""The key of rotating m vectors with a matrix (:mod:`.ops_rotate_vector`)."""

from __future__ import annotations

from rotkit.grading.catalog.quaternions.counts_key import counted
from rotkit.grading.catalog.quaternions.ops_rotate_vector import ex_ops_rotate_vector
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _counts(m):
    mul, add = counted("cost_matrix_rotate_vector")
    return (m * mul, m * add)


def _mistakes(m):
    out = [
        Mistake(
            (9 * m, 9 * m),
            "wrong",
            N_("Each entry of R v sums 3 products: that is 2 additions, not 3."),
        ),
        Mistake((6 * m, 9 * m), "wrong", N_("Multiplications and additions are swapped.")),
        Mistake(
            (27 * m, 18 * m),
            "wrong",
            N_("That is a matrix times a matrix, not a matrix times a vector."),
        ),
        Mistake(
            (3 * m, 2 * m), "wrong", N_("That is one entry of R v per vector; there are three.")
        ),
    ]
    if m > 1:
        # one vector's count, the lecture's answer (told ``other_variant``)
        out.append(Mistake((9, 6), "wrong", N_("That is one vector; there are m.")))
    return out


answer_key(
    ex_ops_rotate_vector,
    expected=_counts,
    mistakes=_mistakes,
    # at m = 3 one entry per vector, (3m, 2m), is one vector's count (9, 6): one answer for
    # two messages of the same code, which the separation of the answers does not see
    condition=lambda m: m != 3,
)
