"""Parameter files: schemas, the loader and the errors for bad input."""

from geomgen.params.errors import GeometryError, ParamError
from geomgen.params.loader import Params, load_params, parse_params, schemas, validate_data

__all__ = ["GeometryError", "ParamError", "Params", "load_params", "parse_params", "schemas", "validate_data"]
