"""The MuJoCo kitchen simulator: the 30 AI2-THOR kitchens, AI2-THOR's agent rules, a Gymnasium env.

Public surface: `load_layout`, `spawn_objects`, `start_pose` (pure data, no MuJoCo),
`KitchenSimulator` and `KitchenEnv` (imported lazily, they load MuJoCo).
"""

from __future__ import annotations

from hiprl.sim.layout import SCENES, TEST_SCENES, TRAIN_SCENES, ReceptacleSpec, RoomLayout, load_layout
from hiprl.sim.spawn import SpawnedObject, spawn_objects, start_pose

__all__ = ["SCENES", "TEST_SCENES", "TRAIN_SCENES", "ReceptacleSpec", "RoomLayout", "load_layout",
           "SpawnedObject", "spawn_objects", "start_pose", "KitchenSimulator", "KitchenEnv"]


def __getattr__(name: str):
    if name == "KitchenSimulator":
        from hiprl.sim.kitchen import KitchenSimulator
        return KitchenSimulator
    if name == "KitchenEnv":
        from hiprl.sim.env import KitchenEnv
        return KitchenEnv
    raise AttributeError(f"module 'hiprl.sim' has no attribute {name!r}")
