"""The quaternions assignment (being laid out as scenarios: its exercises still in one module,
whose names are re-exported here for the code that reaches into it)."""

from rotkit.grading.catalog.quaternions import legacy as _legacy

SCENARIOS = ("legacy",)

globals().update({k: v for k, v in vars(_legacy).items() if not k.startswith("__")})
