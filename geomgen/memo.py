"""Results of pure builders kept for the next call with the same inputs (#32).

A design page evaluates one parameter set after another, each a nudge of the last: most of a
mechanism's parts do not depend on the value being dragged (changing the planting arm's L4
rebuilds neither the gear train nor the cam).  ``memo`` keeps a builder's last results keyed by
the *values* of its arguments, so a part whose inputs did not change is not meshed again, and
``by_identity`` keeps a figure computed from large arrays (the beak's soil sections from its
shells' meshes) for as long as those very arrays come back.

Only pure functions are wrapped: the result depends on the arguments alone, and callers never
change a result in place (the arrays of a kept result are made read-only, so one that tried
would raise rather than corrupt the next call).  The caches are bounded (least recently used
first out), per process and safe to share between threads.
"""

from __future__ import annotations

import dataclasses
import functools
import threading
from collections import OrderedDict
from typing import Any, Callable, Hashable, TypeVar

import numpy as np

F = TypeVar("F", bound=Callable[..., Any])

_CACHES: list[OrderedDict] = []
_LOCK = threading.Lock()
"""Guards every cache's bookkeeping (the builds run outside it): a worker may evaluate in threads."""


_COMPARED: dict[type, tuple[str, ...]] = {}
"""Each dataclass met by ``key_of``: the names of its compared fields."""


def key_of(x: Any) -> Hashable:
    """A hashable key equal for equal values: arrays by shape, dtype and bytes; dataclasses by
    their compared fields; sequences, mappings and scalars by value.

    Raises:
        TypeError: a value of a type with no value key (a manifold, a callable).
    """
    t = type(x)
    if t is float:
        return ("float", x.hex())                        # -0.0 is not 0.0: its results' zeros differ
    if t is tuple or t is list:
        return (t.__name__, tuple(map(key_of, x)))
    if t is int or t is str or t is bool:
        return (t.__name__, x)
    names = _COMPARED.get(t)
    if names is not None:                                # a dataclass met before
        return (t.__qualname__, tuple(key_of(getattr(x, n)) for n in names))
    if isinstance(x, float):
        return ("float", x.hex())
    if x is None or isinstance(x, (bool, int, str, bytes)):
        return (type(x).__name__, x)
    if isinstance(x, np.ndarray):
        return ("nd", x.shape, x.dtype.str, x.tobytes())
    if isinstance(x, np.generic):
        return ("np", x.dtype.str, x.tobytes())
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        _COMPARED[t] = tuple(f.name for f in dataclasses.fields(x) if f.compare)
        return key_of(x)
    if isinstance(x, (tuple, list)):
        return (type(x).__name__, tuple(key_of(v) for v in x))
    if isinstance(x, dict):
        return ("dict", tuple(sorted((str(k), key_of(v)) for k, v in x.items())))
    dump = getattr(x, "model_dump", None)
    if callable(dump):                                           # a pydantic model
        return (type(x).__qualname__, key_of(dump()))
    raise TypeError(f"no value key for a {type(x).__qualname__}")


def _frozen(result: Any) -> Any:
    """Make the arrays a kept result holds read-only (a dataclass's fields, a tuple's items)."""
    if isinstance(result, np.ndarray):
        result.flags.writeable = False
    elif dataclasses.is_dataclass(result) and not isinstance(result, type):
        for f in dataclasses.fields(result):
            v = getattr(result, f.name)
            if isinstance(v, np.ndarray):
                v.flags.writeable = False
    elif isinstance(result, tuple):
        for v in result:
            _frozen(v)
    return result


def memo(maxsize: int = 256) -> Callable[[F], F]:
    """Keep ``maxsize`` results of a pure function, keyed by its arguments' values (``key_of``)."""
    def wrap(fn: F) -> F:
        cache: OrderedDict = OrderedDict()
        _CACHES.append(cache)

        @functools.wraps(fn)
        def inner(*args: Any, **kwargs: Any) -> Any:
            key = (key_of(args), key_of(kwargs))
            with _LOCK:
                if key in cache:
                    cache.move_to_end(key)
                    return cache[key]
            result = _frozen(fn(*args, **kwargs))
            with _LOCK:
                cache[key] = result
                if len(cache) > maxsize:
                    cache.popitem(last=False)
            return result
        return inner  # type: ignore[return-value]
    return wrap


def by_identity(maxsize: int = 512) -> Callable[[F], F]:
    """Keep ``maxsize`` results of a pure function, keyed by the identity of its array arguments
    (too large to key by value: a part's mesh) and the value of the others (``key_of``); the
    cache holds the arrays, so their ids are not reused while it does."""
    def wrap(fn: F) -> F:
        cache: OrderedDict = OrderedDict()
        _CACHES.append(cache)

        @functools.wraps(fn)
        def inner(*args: Any) -> Any:
            arrays = tuple(a for a in args if isinstance(a, np.ndarray))
            key = tuple(("id", id(a)) if isinstance(a, np.ndarray) else key_of(a) for a in args)
            with _LOCK:
                held = cache.get(key)
                if held is not None and all(a is b for a, b in zip(held[0], arrays)):
                    cache.move_to_end(key)
                    return held[1]
            result = fn(*args)
            with _LOCK:
                cache[key] = (arrays, result)
                if len(cache) > maxsize:
                    cache.popitem(last=False)
            return result
        return inner  # type: ignore[return-value]
    return wrap


def clear() -> None:
    """Empty every cache (tests that compare a cold build with a warm one)."""
    with _LOCK:
        for cache in _CACHES:
            cache.clear()
