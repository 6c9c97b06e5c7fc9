"""Hydra's launcher plugins, optional extras of hiprl.

`python -m hiprl -m ... hydra/launcher=NAME` runs a sweep's jobs through one of Hydra's own
launcher plugins; each is an optional extra of the package, configured for this project in
conf/hydra/launcher/NAME.yaml:

| NAME | plugin | extra |
|---|---|---|
| joblib | hydra-joblib-launcher | `pip install 'hiprl[joblib]'` |
| submitit_local, submitit_slurm | hydra-submitit-launcher | `pip install 'hiprl[submitit]'` |
| ray | hydra-ray-launcher | `pip install 'hiprl[ray]'` |

`check_launcher` turns a launcher whose extra is missing into one line naming the install,
before any job starts; without it, our config of that name composes (without a schema) and the
sweep dies in a traceback ending `RuntimeError: Unknown plugin class : 'hydra_plugins....'`.

Each conf/hydra/launcher/NAME.yaml has the name of the plugin's own ConfigStore entry, so
Hydra 1.3 finds our file first (the config directory comes before the ConfigStore in the
search path) and merges it into the plugin's schema of the same name: the launcher gets our
values, the plugin's defaults for the rest, and the plugin's types and keys are enforced.
Hydra warns on every composition that this matching is deprecated; it is what makes
`hydra/launcher=joblib` both ours and typed (a file of another name would change the public
choice), so importing this module silences exactly that warning for these launchers. Every
process that composes a sweep job needs the import, and joblib's and submitit's workers
compose their own: hiprl.runner.app imports this module, and a worker imports
hiprl.runner.app when it unpickles the task function, which it does by reference only while
the undecorated function is reachable under its own name in that module (else cloudpickle
sends it by value and the module is never imported there).
"""

from __future__ import annotations

import importlib.util
import warnings
from dataclasses import dataclass

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException

from hiprl.errors import ConfigError

LAUNCHER_GROUP = "hydra/launcher"


@dataclass(frozen=True)
class LauncherPlugin:
    distribution: str  # the plugin's name on PyPI
    modules: tuple[str, ...]  # what must be importable for the launcher to run
    extra: str  # hiprl's optional extra that installs it


_JOBLIB = LauncherPlugin("hydra-joblib-launcher", ("hydra_plugins.hydra_joblib_launcher", "joblib"), "joblib")
_SUBMITIT = LauncherPlugin(
    "hydra-submitit-launcher", ("hydra_plugins.hydra_submitit_launcher", "submitit"), "submitit"
)
_RAY = LauncherPlugin("hydra-ray-launcher", ("hydra_plugins.hydra_ray_launcher", "ray"), "ray")

# Every `hydra/launcher=NAME` that an extra of hiprl provides; NAMEs not here (Hydra's own
# `basic`, or another installed plugin's) are left to Hydra.
LAUNCHERS: dict[str, LauncherPlugin] = {
    "joblib": _JOBLIB,
    "submitit_local": _SUBMITIT,
    "submitit_slurm": _SUBMITIT,
    "ray": _RAY,
    "ray_aws": _RAY,  # the Ray plugin's AWS launcher; hiprl ships no config for it
}

# conf/hydra/launcher/NAME.yaml shares its name with the plugin's schema on purpose (see above).
warnings.filterwarnings(
    "ignore",
    message=r"\s*'hydra/launcher/(?:joblib|submitit_local|submitit_slurm|ray)' is validated against "
    r"ConfigStore schema with the same name",
    category=UserWarning,
)


def _installed(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a parent package that is missing or broken
        return False


def install_command(name: str) -> str:
    """The install that adds launcher NAME, as the user would type it."""
    return f"pip install 'hiprl[{LAUNCHERS[name].extra}]'"


def chosen_launchers(overrides: list[str]) -> list[str]:
    """The NAMEs of every `hydra/launcher=NAME` among the command line's overrides."""
    parser = OverridesParser.create()
    names: list[str] = []
    for text in overrides:
        if LAUNCHER_GROUP not in text:
            continue
        try:
            override = parser.parse_override(text)
        except HydraException:
            continue  # a malformed override is the app's to report, in its own words
        if override.key_or_group != LAUNCHER_GROUP or override.value() is None:
            continue
        if override.is_sweep_override():
            names.extend(str(value) for value in override.sweep_string_iterator())
        else:
            names.append(override.get_value_element_as_str())
    return names


def check_launcher(overrides: list[str]) -> None:
    """Raise ConfigError, in one line naming the pip install, if a chosen launcher's extra is missing."""
    for name in chosen_launchers(overrides):
        plugin = LAUNCHERS.get(name)
        if plugin is None:
            continue
        missing = [module for module in plugin.modules if not _installed(module)]
        if missing:
            raise ConfigError(
                f"{LAUNCHER_GROUP}={name} needs the launcher plugin {plugin.distribution}, not installed "
                f"here (no module {missing[0]!r}); add it with {install_command(name)} "
                f"(from a checkout: pip install -e '.[{plugin.extra}]')"
            )
