"""The key of three turns about body axes (:mod:`.three_body`)."""

from rotkit.grading.catalog.rotations.predict import turns_3
from rotkit.grading.catalog.rotations.three_body import ex3_3_three
from rotkit.grading.exercises import answer_key

answer_key(ex3_3_three, factors=turns_3)
