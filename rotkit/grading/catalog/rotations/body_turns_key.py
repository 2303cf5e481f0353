"""The key of Exercice 3.3 cas a and b (:mod:`.body_turns`)."""

from rotkit.grading.catalog.rotations.body_turns import ex3_3a, ex3_3b
from rotkit.grading.catalog.rotations.two_turns import turns_a, turns_b
from rotkit.grading.catalog.rotations.two_turns_key import angle_inside
from rotkit.grading.exercises import answer_key

answer_key(ex3_3a, factors=turns_a, condition=angle_inside("body"))
answer_key(ex3_3b, factors=turns_b)
