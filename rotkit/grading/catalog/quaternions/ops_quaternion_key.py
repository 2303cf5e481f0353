"""The key of composing k quaternions (:mod:`.ops_quaternion`)."""

from rotkit.grading.catalog.quaternions.counts_key import chain_counts, chain_mistakes
from rotkit.grading.catalog.quaternions.ops_quaternion import ex_ops_quaternion
from rotkit.grading.exercises import answer_key

answer_key(
    ex_ops_quaternion,
    expected=lambda k: chain_counts("cost_quaternion_composition", k),
    mistakes=chain_mistakes("cost_quaternion_composition", "quaternions"),
)
