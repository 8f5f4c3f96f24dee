"""Old forms of calls that still work for one release, with a warning naming the new form.

Warnings are :class:`~seislvl.errors.SeislvlDeprecationWarning`; the command line always
shows them, Python as any DeprecationWarning.
"""

from __future__ import annotations

import functools
import inspect
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

from seislvl.errors import SeislvlDeprecationWarning

__all__ = ["keyword_only", "renamed_attribute"]

_F = TypeVar("_F", bound=Callable[..., Any])


def keyword_only(*names: str) -> Callable[[_F], _F]:
    """Parameters ``names`` of the decorated function became keyword-only.

    Passed by position (the form of the last release), they are still taken, in the order
    of ``names``, and a warning asks for ``name=value``.

    Parameters
    ----------
    *names
        The keyword-only parameters, in their former positional order.

    Returns
    -------
    callable
        The decorator.
    """

    def decorate(func: _F) -> _F:
        params = inspect.signature(func).parameters.values()
        n_positional = sum(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params)

        @functools.wraps(func)
        def call(*args: Any, **kwargs: Any) -> Any:
            extra = args[n_positional:]
            if extra:
                given = names[: len(extra)]
                warnings.warn(
                    f"{func.__name__}: give {', '.join(f'{n}=' for n in given)} by keyword "
                    "(they are keyword-only; by position they work for one more release)",
                    SeislvlDeprecationWarning,
                    stacklevel=2,
                )
                kwargs.update(zip(given, extra, strict=True))
            return func(*args[:n_positional], **kwargs)

        return call  # type: ignore[return-value]

    return decorate


def renamed_attribute(obj: object, old: str, new: str) -> Any:
    """The value of ``obj.new`` for code that still reads ``obj.old``, with a warning.

    Parameters
    ----------
    obj
        The result object.
    old, new
        The former and the present attribute names.

    Returns
    -------
    object
        ``getattr(obj, new)``.
    """
    warnings.warn(
        f"{type(obj).__name__}.{old} is deprecated: use {type(obj).__name__}.{new}",
        SeislvlDeprecationWarning,
        stacklevel=3,
    )
    return getattr(obj, new)
