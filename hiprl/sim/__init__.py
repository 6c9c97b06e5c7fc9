"""The MuJoCo simulator: the 30 AI2-THOR kitchens and generated multi-room houses, AI2-THOR's
agent rules, a Gymnasium env.

Public surface: `Simulator`, the interface every backend meets (hiprl.sim.interface);
`load_layout`, `spawn_objects`, `start_pose` (kitchens) and `generate_house`, `load_house`,
`path_length`, `start_pose_near` (houses), all pure data, no MuJoCo;
`KitchenSimulator`, `HouseSimulator`, `KitchenEnv` and `HouseEnv` (imported lazily, they load MuJoCo).
"""

from __future__ import annotations

from hiprl.sim.house_layout import (
    HOUSE_SPLITS,
    TRAIN_HOUSES,
    UNSEEN_HOUSES,
    Doorway,
    HouseLayout,
    HouseObject,
    HouseObjectState,
    Room,
    generate_house,
    house_name,
    load_house,
    parse_house_name,
    path_length,
    start_pose_near,
    viewing_poses,
)
from hiprl.sim.interface import Simulator
from hiprl.sim.layout import SCENES, TEST_SCENES, TRAIN_SCENES, ReceptacleSpec, RoomLayout, load_layout
from hiprl.sim.spawn import SpawnedObject, spawn_objects, start_pose

__all__ = [
    "HOUSE_SPLITS",
    "SCENES",
    "TEST_SCENES",
    "TRAIN_HOUSES",
    "TRAIN_SCENES",
    "UNSEEN_HOUSES",
    "Doorway",
    "HouseEnv",
    "HouseLayout",
    "HouseObject",
    "HouseObjectState",
    "HouseSimulator",
    "KitchenEnv",
    "KitchenSimulator",
    "ReceptacleSpec",
    "Room",
    "RoomLayout",
    "Simulator",
    "SpawnedObject",
    "generate_house",
    "house_name",
    "load_house",
    "load_layout",
    "parse_house_name",
    "path_length",
    "spawn_objects",
    "start_pose",
    "start_pose_near",
    "viewing_poses",
]


def __getattr__(name: str):
    if name == "KitchenSimulator":
        from hiprl.sim.kitchen import KitchenSimulator
        return KitchenSimulator
    if name == "HouseSimulator":
        from hiprl.sim.house import HouseSimulator
        return HouseSimulator
    if name == "KitchenEnv":
        from hiprl.sim.env import KitchenEnv
        return KitchenEnv
    if name == "HouseEnv":
        from hiprl.sim.env import HouseEnv
        return HouseEnv
    raise AttributeError(f"module 'hiprl.sim' has no attribute {name!r}")
