"""Checks a composed config before any work starts.

Each component node's schema is its `_target_`'s signature: every key must be
a parameter of the target, and values must match the parameter's annotation
(int, float, str, bool, Literal choices, sequences, optional values). Nested
`_target_` nodes are checked the same way. Problems are ConfigErrors whose
message names the key, the value and what was expected, in one line.
"""

from __future__ import annotations

import importlib
import inspect
import types
import typing
from collections.abc import Sequence
from typing import Any, Literal, Union

from omegaconf import DictConfig, ListConfig, OmegaConf

from hiprl.config import Backend
from hiprl.errors import ConfigError
from hiprl.ray_support import require_ray
from hiprl.runner.references import reference_rows_path

COMPONENT_GROUPS: tuple[str, ...] = (
    "task", "simulator", "perception", "navigation", "planner", "controller", "mode", "logger",
)


def import_target(path: str, where: str) -> Any:
    module_name, _, attribute = path.rpartition(".")
    try:
        return getattr(importlib.import_module(module_name), attribute)
    except (ImportError, AttributeError, ValueError) as error:
        raise ConfigError(f"{where}: cannot import _target_ {path!r} ({error})") from None


def _parameters(target: Any) -> tuple[dict[str, inspect.Parameter], bool, dict[str, Any]]:
    function = target.__init__ if inspect.isclass(target) else target
    signature = inspect.signature(function)
    try:
        hints = typing.get_type_hints(function)
    except Exception:  # unresolvable annotations: check names only
        hints = {}
    parameters = {
        name: p for name, p in signature.parameters.items()
        if name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    }
    takes_any_keyword = any(p.kind is p.VAR_KEYWORD for p in signature.parameters.values())
    return parameters, takes_any_keyword, hints


def parameters_of(target: Any) -> set[str]:
    """Names of the keyword parameters `target` accepts."""
    return set(_parameters(target)[0])


def _matches(value: Any, annotation: Any) -> bool:
    if annotation is Any or annotation is inspect.Parameter.empty:
        return True
    origin = typing.get_origin(annotation)
    if origin is Literal:
        return value in typing.get_args(annotation)
    if origin in (Union, types.UnionType):
        return any(_matches(value, option) for option in typing.get_args(annotation))
    if annotation is type(None):
        return value is None
    if annotation is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if annotation is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if annotation in (str, bool):
        return isinstance(value, annotation)
    if origin in (list, tuple, Sequence, typing.get_origin(Sequence[int])) or annotation in (list, tuple):
        if not isinstance(value, (list, tuple)):
            return False
        item_types = [a for a in typing.get_args(annotation) if a is not Ellipsis]
        return len(item_types) != 1 or all(_matches(v, item_types[0]) for v in value)
    if origin is dict or annotation is dict:
        return isinstance(value, dict)
    return True  # a type we do not check statically (objects built by the runner)


def _describe(annotation: Any) -> str:
    if typing.get_origin(annotation) is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(annotation))
    return getattr(annotation, "__name__", None) or str(annotation).replace("typing.", "")


def validate_component(where: str, node: Any) -> None:
    """Check one `_target_` node (recursively) against its target's signature."""
    if not isinstance(node, DictConfig) or "_target_" not in node:
        raise ConfigError(f"{where}: expected a component with a _target_, got {node!r}")
    target = import_target(str(node._target_), where)
    parameters, takes_any_keyword, hints = _parameters(target)
    for key in node:
        key = str(key)
        if key.startswith("_"):
            continue
        value = node[key]
        if isinstance(value, DictConfig) and "_target_" in value:
            validate_component(f"{where}.{key}", value)
            continue
        if key not in parameters:
            if takes_any_keyword:
                continue
            valid = ", ".join(sorted(parameters)) or "none"
            raise ConfigError(f"{where}.{key}: unknown key for {node._target_} (valid keys: {valid})")
        plain = OmegaConf.to_container(value, resolve=True) if isinstance(value, (DictConfig, ListConfig)) else value
        annotation = hints.get(key, parameters[key].annotation)
        if not _matches(plain, annotation):
            raise ConfigError(f"{where}.{key}={plain!r}: expected {_describe(annotation)}")


def validate_config(cfg: DictConfig) -> None:
    """Validate a composed hiprl config; raises ConfigError with a one-line message."""
    if cfg.eval.episodes < 1:
        raise ConfigError(f"eval.episodes={cfg.eval.episodes}: must be at least 1")
    if cfg.eval.workers < 1:
        raise ConfigError(f"eval.workers={cfg.eval.workers}: must be at least 1")
    if Backend(cfg.eval.backend) is Backend.ray:
        require_ray("eval.backend=ray")  # the optional extra, before any work starts
    for group in COMPONENT_GROUPS:
        validate_component(group, cfg[group])
    validate_component("eval.reference", cfg.eval.reference)
    validate_component("eval.baseline", cfg.eval.baseline)
    if cfg.eval.reference_from is not None:
        reference_rows_path(cfg.eval.reference_from)
