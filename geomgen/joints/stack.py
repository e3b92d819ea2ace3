"""A shaft's axial stack: what sits along it, from one end to the other, gaps included.

The shaft is cut to the stack's length, so the stack is the shaft's drawing in one line.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class StackItem:
    """One piece of a stack: what it is and the z range it takes on the shaft, mm; ``ring`` is
    the designation of a retaining ring bought for it (``DIN 471 12x1``), else empty."""

    what: str
    z0: float
    z1: float
    ring: str = ""

    @property
    def length(self) -> float:
        """Its length along the shaft, mm."""
        return self.z1 - self.z0


@dataclass(frozen=True)
class Stack:
    """A shaft's items from its lower end up, each starting where the last ends.

    Raises:
        ValueError: the items leave a hole, overlap or run backwards.
    """

    shaft: str
    items: tuple[StackItem, ...]

    def __post_init__(self) -> None:
        if not self.items:
            raise ValueError(f"shaft {self.shaft}: an empty stack")
        for a, b in zip(self.items, self.items[1:]):
            if abs(a.z1 - b.z0) > 1e-9:
                raise ValueError(f"shaft {self.shaft}: {a.what} ends at {a.z1:g} mm but {b.what} starts at {b.z0:g} mm")
        for it in self.items:
            if it.z1 < it.z0:
                raise ValueError(f"shaft {self.shaft}: {it.what} runs backwards")

    @property
    def z0(self) -> float:
        """The shaft's lower end, mm."""
        return self.items[0].z0

    @property
    def z1(self) -> float:
        """The shaft's upper end, mm."""
        return self.items[-1].z1

    @property
    def length(self) -> float:
        """The shaft's cut length: the sum of its items, mm."""
        return sum(it.length for it in self.items)

    def row(self) -> dict:
        """For the report: the shaft, its length and each item with its length."""
        return {"shaft": self.shaft, "length_mm": round(self.length, 6),
                "items": [{"what": it.what, "length_mm": round(it.length, 6), "z_mm": [it.z0, it.z1]}
                          for it in self.items if it.length > 0]}


def stack_of(shaft: str, pieces: list[tuple]) -> Stack:
    """A stack of (what, z0, z1) pieces (mm), or (what, z0, z1, ring) for a retaining ring, put
    in order, with a ``gap`` item wherever one piece ends short of the next.

    Raises:
        ValueError: two pieces overlap.
    """
    items: list[StackItem] = []
    for what, z0, z1, *ring in sorted(pieces, key=lambda q: (q[1], q[2])):
        if items and z0 < items[-1].z1 - 1e-9:
            raise ValueError(f"shaft {shaft}: {what} ({z0:g} to {z1:g} mm) overlaps {items[-1].what}")
        if items and z0 > items[-1].z1 + 1e-9:
            items.append(StackItem("gap", items[-1].z1, z0))
        items.append(StackItem(what, items[-1].z1 if items and abs(z0 - items[-1].z1) <= 1e-9 else z0, z1,
                               *ring))
    return Stack(shaft, tuple(items))
