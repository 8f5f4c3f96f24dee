"""Scale-out on Dask: a context manager that yields a ``distributed.Client``.

``"local"`` starts a ``LocalCluster`` of worker processes (one thread each, as many as CPU
cores; ``"local:N"`` for N workers) and closes it afterwards; any other string is the address
of a running ``dask.distributed`` scheduler; a ``Client`` is used as it is.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from seislvl.errors import ConfigError

__all__ = ["dask_client"]


@contextmanager
def dask_client(spec: str | Any) -> Iterator[Any]:
    """Yield a Dask client for ``spec`` (see the module docstring).

    Raises
    ------
    ConfigError
        For a malformed ``local:N``, a scheduler that cannot be reached, or Dask not
        installed (it is the optional extra ``seislvl[dask]``).
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ConfigError(
            "dask", spec, "Dask installed: pip install 'seislvl[dask]' (optional extra)"
        ) from None

    if isinstance(spec, Client):
        yield spec
        return
    if not isinstance(spec, str) or not spec:
        raise ConfigError("dask", spec, "'local', 'local:N' or a scheduler address")
    if spec == "local" or spec.startswith("local:"):
        n = os.cpu_count() or 2
        if spec.startswith("local:"):
            try:
                n = int(spec.split(":", 1)[1])
            except ValueError:
                n = 0
            if n < 1:
                raise ConfigError("dask", spec, "local:N with N >= 1")
        with (
            LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cluster,
            Client(cluster) as client,
        ):
            yield client
        return
    try:
        client = Client(spec, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise ConfigError("dask", spec, f"a reachable scheduler ({exc})") from None
    try:
        yield client
    finally:
        client.close()
