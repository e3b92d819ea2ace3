"""Schema of a spur-gear set: the module, rack coefficients and backlash shared by its gears."""

from __future__ import annotations

from pydantic import Field

from geomgen.params.common import Table


class RackSettings(Table):
    """Basic rack and manufacturing settings of every gear in a train (ISO 53 defaults)."""

    m: float = Field(gt=0.05, le=50.0, description="module, mm")
    alpha: float = Field(20.0, ge=10.0, le=35.0, description="pressure angle, deg")
    b: float = Field(gt=0.0, le=500.0, description="face width, mm")
    ha: float = Field(1.0, gt=0.0, le=2.0, description="addendum coefficient ha*")
    hf: float = Field(1.25, gt=0.0, le=2.5, description="dedendum coefficient hf*")
    rho_f: float = Field(0.38, ge=0.0, le=0.6, description="rack tip fillet radius coefficient")
    backlash: float = Field(0.1, ge=0.0, le=2.0,
                            description="circumferential backlash of each mesh on the pitch circle, mm")
