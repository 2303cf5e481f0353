"""The key of composing k matrices (:mod:`.ops_matrix`)."""

from rotkit.grading.catalog.quaternions.counts_key import chain_counts, chain_mistakes
from rotkit.grading.catalog.quaternions.ops_matrix import ex_ops_matrix
from rotkit.grading.exercises import answer_key

answer_key(
    ex_ops_matrix,
    expected=lambda k: chain_counts("cost_matrix_composition", k),
    mistakes=chain_mistakes("cost_matrix_composition", "matrices"),
)
