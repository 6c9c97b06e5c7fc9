"""`python -m hiprl`: the Hydra app.

Before Hydra runs anything, every job the command line describes (one, or
each combination of a `-m` sweep) is composed and validated, so that a typo
in an override, an unknown option or an invalid value fails in one line and
no job of a sweep starts with a config that cannot run.
"""

from __future__ import annotations

import itertools
import re
import sys
from collections.abc import Sequence

import hydra
from hydra import compose, initialize_config_dir
from hydra._internal.utils import get_args_parser
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException

from hiprl.config import register_configs
from hiprl.errors import HiprlError
from hiprl.resources import CONF_DIR
from hiprl.runner.build import build
from hiprl.runner.launchers import check_launcher
from hiprl.runner.validate import validate_config

CONFIG_NAME = "config"


def _one_line(error: Exception) -> str:
    """Hydra's and OmegaConf's messages span several lines; keep what names the problem."""
    text = str(error)
    available = re.search(r"Available options in '([^']+)':\s*\n((?:\s+\S+\n?)+)", text)
    first = text.strip().splitlines()[0] if text.strip() else type(error).__name__
    if available:
        options = ", ".join(available.group(2).split())
        return f"{first} (available options in '{available.group(1)}': {options})"
    cause = error.__cause__ or error.__context__
    if isinstance(cause, OmegaConfBaseException):
        return f"{first} {str(cause).strip().splitlines()[0]}"
    if "is not in struct" in text:
        key = re.search(r"Key '([^']+)' is not in struct", text)
        return f"{first} no such key{f' {key.group(1)!r}' if key else ''}"
    return first


def _job_overrides(overrides: list[str], multirun: bool) -> list[list[str]]:
    """The override list of each job the command line describes."""
    parsed = OverridesParser.create().parse_overrides(overrides)
    choices: list[list[str]] = []
    for override in parsed:
        if override.key_or_group.startswith("hydra"):
            continue  # Hydra's own settings are Hydra's to check
        prefix = {"ADD": "+", "FORCE_ADD": "++", "DEL": "~"}.get(override.type.name, "")
        key = f"{prefix}{override.key_or_group}" + (f"@{override.package}" if override.package else "")
        if multirun and override.is_sweep_override():
            values = list(override.sweep_string_iterator())
        else:
            values = [override.get_value_element_as_str()] if override.value() is not None else ["null"]
        choices.append([f"{key}={value}" if override.type.name != "DEL" else key for value in values])
    return [list(job) for job in itertools.product(*choices)]


def compose_app_config(overrides: Sequence[str] = (), return_hydra_config: bool = False) -> DictConfig:
    """The config `python -m hiprl` composes for these command-line overrides, not validated and
    not run (benchmarks and tests build parts of the app from it); with `return_hydra_config`,
    Hydra's own node (`cfg.hydra`: launcher, sweeper, choices) too."""
    register_configs()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(config_name=CONFIG_NAME, overrides=list(overrides), return_hydra_config=return_hydra_config)
    finally:
        GlobalHydra.instance().clear()


def check_command_line(argv: list[str]) -> None:
    """Compose and validate every job of `argv`; raises HiprlError with a one-line message."""
    args = get_args_parser().parse_intermixed_args(argv)
    if args.help or args.hydra_help or args.info or args.shell_completion:
        return
    check_launcher(args.overrides)
    register_configs()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            for job in _job_overrides(args.overrides, args.multirun):
                try:
                    cfg = compose(config_name=CONFIG_NAME, overrides=job)
                except (HydraException, OmegaConfBaseException) as error:
                    raise HiprlError(_one_line(error)) from None
                if args.cfg is None:
                    try:
                        validate_config(cfg)
                    except OmegaConfBaseException as error:
                        raise HiprlError(_one_line(error)) from None
    finally:
        GlobalHydra.instance().clear()


def run_job(cfg: DictConfig) -> object:
    """One run, or one job of a sweep (`-m`; `hiprl.runner.sweep.run_sweep_job` says what a
    sweep job adds: skip if complete, a failure recorded instead of stopping the sweep)."""
    from hiprl.runner import sweep

    if sweep.in_sweep():
        return sweep.run_sweep_job(cfg)
    try:
        validate_config(cfg)
        run = build(cfg.mode)
        return run(cfg)
    except HiprlError as error:
        print(f"hiprl: error: {error}", file=sys.stderr)
        sys.exit(2)


# The undecorated function under its own name: a launcher's workers (joblib, submitit) then
# unpickle it by reference, importing this module (and so hiprl.runner.launchers).
_run_job = hydra.main(config_path=str(CONF_DIR), config_name=CONFIG_NAME, version_base="1.3")(run_job)


def main(argv: list[str] | None = None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    try:
        check_command_line(argv)
    except HiprlError as error:
        print(f"hiprl: error: {error}", file=sys.stderr)
        sys.exit(2)
    sys.argv = [sys.argv[0], *argv]
    _run_job()
