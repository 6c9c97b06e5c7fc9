"""The simulator interface: what every backend offers the rest of hiprl.

Agents, tasks, the perception dataset and the runner see a simulator only
through `Simulator`. The MuJoCo kitchens (`hiprl.sim.kitchen.KitchenSimulator`)
and houses (`hiprl.sim.house.HouseSimulator`) are two backends of it; another one,
for instance over AI2-THOR's own controller, is a class with these members and a
config under `conf/simulator/` whose `_target_` names it. The runner builds it
with `hydra.utils.instantiate(cfg.simulator, scene=...)`, once per scene and
worker, and then only resets, steps and observes it.

The rules a backend keeps, beyond these signatures, are AI2-THOR's agent rules
and the value types of `hiprl.sim.types` (world frame, z-depth in metres,
segmentation indices into `instance_ids`), and:
- same scene and seed, same episode: `reset(seed)` places the same objects and
  the same start pose every time, whatever ran before;
- only the asked modalities are rendered (None: the constructor's; (): none);
- every `step` counts one primitive action, a failed one too, and a failure
  is the result's `error`, never an exception; bad arguments are.
`tests/sim/test_simulator_contract.py` checks every backend against them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from hiprl.ontology import Vocabulary
from hiprl.sim.layout import RoomLayout
from hiprl.sim.types import Action, AgentPose, Observation, SceneMetadata, StepResult


@runtime_checkable
class Simulator(Protocol):
    #: The classes the scene's ids are labelled in (IQUAD's for kitchens, EQA's for houses).
    vocabulary: Vocabulary
    #: The scene as data: reachable floor, walls, and receptacles with their opening poses.
    layout: RoomLayout
    #: Camera resolution in pixels, and the modalities observed when none are named.
    width: int
    height: int
    modalities: tuple[str, ...]
    #: `rgb_hires` is rendered at this many times width x height.
    hires_scale: int
    #: Primitive actions taken since the last reset.
    steps: int

    @property
    def intrinsics(self) -> tuple[float, float, float, float]:
        """(fx, fy, cx, cy) of the camera at the current resolution."""
        ...

    @property
    def pose(self) -> AgentPose: ...

    @property
    def held_object(self) -> str | None: ...

    def reset(self, seed: int, pose: AgentPose | None = None,
              modalities: Sequence[str] | None = None) -> Observation:
        """Start episode `seed` (at `pose`, or the episode's own start) and observe."""
        ...

    def step(self, action: Action, modalities: Sequence[str] | None = None) -> StepResult:
        """Apply one primitive action and observe."""
        ...

    def observe(self, modalities: Sequence[str] | None = None) -> Observation:
        """Observe without acting."""
        ...

    def metadata(self) -> SceneMetadata:
        """The true scene, with visibility from the current view (GT modes, oracles, answers)."""
        ...

    def teleport(self, pose: AgentPose) -> bool:
        """Put the agent at a reachable pose; False, and nothing moves, for any other."""
        ...

    def close(self) -> None:
        """Free the renderer; the simulator is not used again."""
        ...
