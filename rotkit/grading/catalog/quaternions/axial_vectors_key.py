"""The key of the axial vectors (:mod:`.axial_vectors`)."""

from rotkit.grading.catalog.quaternions.axial_vectors import AXIAL, ex_axial_vectors
from rotkit.grading.exercises import answer_key

answer_key(ex_axial_vectors, expected=lambda quantities: {q for q in quantities if q in AXIAL})
