"""The inputs of the write-your-own-function exercises (10) and (11), and their partial
credit: generic inputs, angles near 0 and near 180° (shared by :mod:`.rodrigues_key` and
:mod:`.axis_angle_key`)."""

from __future__ import annotations

import math

from rotkit._validate import TOL
from rotkit.grading.function_answers import shown_part
from rotkit.grading.i18n import N_, _

#: A case's label (data, English) → the labels of its angle and axis, to show it translated.
_CASE_PARTS: dict[str, tuple[str, str, str]] = {}


def case_label(template: str, a_label: str, n_label: str) -> str:
    """The label of a case of (10) or (11), ``template`` (marked with ``N_``) filled in
    English; its parts are kept to show it in the current language (:func:`shown_case`)."""
    label = template.format(angle=a_label, axis=n_label)
    _CASE_PARTS[label] = (template, a_label, n_label)
    return label


def shown_case(label: str) -> str | None:
    """A case's label of (10) or (11) in the current language (None for another label)."""
    parts = _CASE_PARTS.get(label)
    if parts is None:
        return None
    template, a_label, n_label = parts
    return _(template).format(angle=shown_part(a_label), axis=shown_part(n_label))


def angle_category(angle: float) -> str:
    """Which kind of input a rotation by ``angle`` is, for partial credit."""
    reduced = abs(math.remainder(float(angle), 2 * math.pi))
    if reduced < TOL:
        return "near 0"
    if abs(reduced - math.pi) < TOL:
        return "near π"
    return "generic"


#: Partial credit of the write-your-own (10) and (11): half for the generic inputs, a quarter
#: for the angles near 0 and near 180° each, where the textbook formulas break.
EDGE_WEIGHTS = {
    "generic": (0.5, N_("generic inputs")),
    "near 0": (0.25, N_("angles near 0")),
    "near π": (0.25, N_("angles near 180° (see Limitations)")),
}
