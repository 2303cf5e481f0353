"""What the keys of the operation counts share (:mod:`.ops_matrix_key`,
:mod:`.ops_quaternion_key`): the counts of rotkit.sym, and the mistakes of a chain of k."""

from __future__ import annotations

from rotkit.grading.exercises import Mistake
from rotkit.grading.i18n import N_


def counted(name: str) -> tuple[int, int]:
    """(multiplications, additions) counted by rotkit.sym.counts from the expressions themselves
    (imported on first use: a self-check stays fast to import)."""
    from rotkit import sym

    count = getattr(sym, name)()
    return (count.mul, count.add)


def chain_counts(name: str, k: int) -> tuple[int, int]:
    """The counts of k − 1 products of the kind ``name`` counts."""
    mul, add = counted(name)
    return ((k - 1) * mul, (k - 1) * add)


#: The messages of the counts of a chain of k products, by what is composed.
_CHAIN_MESSAGES = {
    "matrices": (
        N_("That is k products; composing k matrices takes k − 1."),
        N_("That is one product of two matrices; there are k − 1."),
    ),
    "quaternions": (
        N_("That is k products; composing k quaternions takes k − 1."),
        N_("That is one product of two quaternions; there are k − 1."),
    ),
}


def chain_mistakes(name: str, what: str):
    """The mistakes of composing k rotations (``what``: "matrices" or "quaternions"); one
    product of two is the slide's table, the lecture's answer (told ``other_variant``)."""
    k_products, one_product = _CHAIN_MESSAGES[what]

    def mistakes(k):
        mul, add = counted(name)
        out = [
            Mistake((k * mul, k * add), "wrong", k_products),
            Mistake(
                ((k - 1) * add, (k - 1) * mul),
                "wrong",
                N_("Multiplications and additions are swapped."),
            ),
        ]
        if k > 2:
            out.append(Mistake((mul, add), "wrong", one_product))
        return out

    return mistakes
