"""CheckMetadata (sanitize, last; save, last): nbgrader's ``CheckCellMetadata``, its JSON
schema checked and compiled once per process.

nbgrader's metadata validator calls ``jsonschema.validate(metadata, schema)`` for every cell,
which checks the schema against its metaschema and builds a new validator each time: a fifth
of the gradebook writer's CPU on the course (measured, December 2026). Here the validator is
built once; every check nbgrader makes (schema version, the schema itself, then
:class:`~nbgrader.nbgraderformat.v3.MetadataValidatorV3`'s own: grade ids, points, markdown
and task cells, unique ids) is the same, with the same errors.
"""

from __future__ import annotations

import traceback

import jsonschema
from nbgrader.nbgraderformat.common import (
    BaseMetadataValidator,
    SchemaTooNewError,
    SchemaTooOldError,
    ValidationError,
)
from nbgrader.nbgraderformat.v3 import MetadataValidatorV3
from nbgrader.preprocessors import CheckCellMetadata

#: nbgrader's schema of each version, checked and compiled (the schema is nbgrader's file).
_VALIDATORS: dict[int, object] = {}


def _compiled(version: int, schema: dict):
    if version not in _VALIDATORS:
        cls = jsonschema.validators.validator_for(schema)
        cls.check_schema(schema)  # what jsonschema.validate checks at each call
        _VALIDATORS[version] = cls(schema)
    return _VALIDATORS[version]


class _CompiledSchema(BaseMetadataValidator):
    """``BaseMetadataValidator.validate_cell`` (nbgrader 0.9) with the compiled schema."""

    def validate_cell(self, cell) -> None:
        if "nbgrader" not in cell.metadata:
            return
        meta = cell.metadata["nbgrader"]
        schema = meta.get("schema_version", 0)
        if schema < self.schema_version:
            raise SchemaTooOldError(
                f"Outdated schema version: {schema} (expected {self.schema_version})",
                schema, self.schema_version,
            )  # fmt: skip
        if schema > self.schema_version:
            raise SchemaTooNewError(
                f"Schema version is too new: {schema} (expected {self.schema_version})",
                schema, self.schema_version,
            )  # fmt: skip
        validator = _compiled(self.schema_version, self.schema)
        error = jsonschema.exceptions.best_match(validator.iter_errors(meta))
        if error is not None:
            raise error


class MetadataValidator(MetadataValidatorV3, _CompiledSchema):
    """nbgrader's v3 validator; its ``super().validate_cell`` reaches :class:`_CompiledSchema`
    (the method resolution order: this, v3, _CompiledSchema, nbgrader's base)."""


class CheckMetadata(CheckCellMetadata):
    """``CheckCellMetadata`` with :class:`MetadataValidator`."""

    def preprocess(self, nb, resources):
        try:
            MetadataValidator().validate_nb(nb)
        except ValidationError:
            self.log.error(traceback.format_exc())
            msg = "Notebook failed to validate; the nbgrader metadata may be corrupted."
            self.log.error(msg)
            raise ValidationError(msg) from None
        return nb, resources
