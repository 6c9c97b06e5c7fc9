"""Ray, for the two layers that can run on it (evaluation in the runner, A3C in learning).

Ray is an optional extra: `require_ray` turns its absence into one line naming the
install, `ray_session` connects (or starts a local instance) for the length of a run.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from hiprl.errors import ConfigError

RAY_INSTALL = "pip install 'hiprl[ray]' (from a checkout: pip install -e '.[ray]')"
# Passed on to Ray's workers (a cluster's need them; a local instance's inherit them anyway).
RAY_WORKER_ENV = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "EGL_DEVICE_ID")


def require_ray(setting: str) -> Any:
    """The `ray` module; a one-line ConfigError naming the install when it is missing."""
    try:
        return importlib.import_module("ray")
    except ImportError:
        raise ConfigError(f"{setting}: Ray is not installed; add it with {RAY_INSTALL}") from None


@contextmanager
def ray_session(address: str | None, setting: str) -> Iterator[Any]:
    """The `ray` module, connected: to the Ray instance this process already joined, else to
    `address` (None: Ray's default, see EvalConfig.ray_address). A Ray connection made here
    is closed on leaving (a local instance started here stops with it)."""
    ray = require_ray(setting)
    if ray.is_initialized():
        yield ray
        return
    env_vars = {name: os.environ[name] for name in RAY_WORKER_ENV if name in os.environ}
    options: dict[str, Any] = {"runtime_env": {"env_vars": env_vars}} if env_vars else {}
    if address is None and "RAY_ADDRESS" not in os.environ:
        options["include_dashboard"] = False  # a new local instance: starts faster without it
    try:
        ray.init(address=address, **options)
    except (ConnectionError, ValueError, RuntimeError) as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise ConfigError(f"{setting}: cannot connect to Ray at {address or 'the default address'}: {first}") from None
    try:
        yield ray
    finally:
        ray.shutdown()


def ray_actor_cpus(ray: Any, actors: int) -> float:
    """CPUs to ask for each of `actors` actors: one each, or an equal share of the cluster's
    when it has fewer (then they share cores, as that many local processes would)."""
    cpus = ray.cluster_resources().get("CPU", 1.0)
    return 1.0 if cpus >= actors else cpus / actors
