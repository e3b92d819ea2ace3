"""PNG plots for the human report (matplotlib, Agg backend, no timestamps)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from geomgen.mechanisms.assembly import Assembly  # noqa: E402
from geomgen.profiles.contour import discretize  # noqa: E402

_PNG_META = {"Software": None}


def _placed_outline(assembly: Assembly, name: str, tol: float) -> np.ndarray:
    part = next(p for p in assembly.parts if p.name == name)
    xy = discretize(part.profile.outer, tol)
    m = assembly.placements[name].matrix()
    return xy @ m[:2, :2].T + m[:2, 3]


def plot_gear_mesh(assembly: Assembly, gear_a: str, gear_b: str, path: Path, *,
                   tol: float = 0.01) -> None:
    """Two placed gears, whole and zoomed on their mesh, to ``path`` (PNG).

    Args:
        assembly: the built mechanism, holding both gears and their placements.
        gear_a, gear_b: part names of the two gears.
        path: the PNG to write.
        tol: chordal tolerance for the outlines, mm.
    """
    a = _placed_outline(assembly, gear_a, tol)
    b = _placed_outline(assembly, gear_b, tol)
    ca = np.array(assembly.placements[gear_a].translate[:2])
    cb = np.array(assembly.placements[gear_b].translate[:2])
    contact = (ca + cb) / 2.0
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
    for ax, zoom in zip(axes, (None, 6.0)):
        for xy, colour, label in ((a, "0.35", gear_a), (b, "tab:blue", gear_b)):
            ax.fill(xy[:, 0], xy[:, 1], color=colour, alpha=0.35, lw=0)
            ax.plot(np.r_[xy[:, 0], xy[:1, 0]], np.r_[xy[:, 1], xy[:1, 1]], color=colour, lw=0.7, label=label)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        if zoom:
            ax.set_xlim(contact[0] - zoom, contact[0] + zoom)
            ax.set_ylim(contact[1] - zoom, contact[1] + zoom)
            ax.set_title("mesh, zoomed")
        else:
            ax.set_title(f"{gear_a} meshing {gear_b}")
            ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata=_PNG_META)
    plt.close(fig)
