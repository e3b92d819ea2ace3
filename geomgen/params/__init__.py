"""Parameter files: schemas, the loader and the errors for bad input."""

from geomgen.params.errors import GeometryError, ParamError
from geomgen.params.loader import SCHEMAS, Params, load_params, parse_params

__all__ = ["GeometryError", "ParamError", "Params", "SCHEMAS", "load_params", "parse_params"]
