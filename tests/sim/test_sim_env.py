"""The Gymnasium environment and the show command."""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium.utils.env_checker import check_env

import hiprl  # noqa: F401  (registers hiprl/Kitchen-v0 and hiprl/House-v0)
from hiprl.sim.env import MAX_OBJECT_SLOTS, KitchenEnv
from hiprl.sim.show import main as show


def test_registered_env_passes_the_checker():
    env = gymnasium.make("hiprl/Kitchen-v0", scene="FloorPlan2", width=32, height=32,
                         observations=("rgb", "depth", "segmentation"))
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_actions_decode_and_fail_with_reasons():
    env = KitchenEnv("FloorPlan3", 32, 32)
    observation, info = env.reset(seed=1)
    assert set(observation) == {"depth", "segmentation", "pose"}
    assert env.decode(0).name == "MoveAhead"
    first_open = 5
    assert env.decode(first_open).name == "OpenObject" and env.decode(first_open).object_id == info["object_ids"][0]
    last_open_slot = first_open + MAX_OBJECT_SLOTS - 1  # past the episode's objects
    _, reward, _terminated, _truncated, info = env.step(last_open_slot)
    assert info["error"] == "unknown object" and not info["success"] and reward == 0.0
    again, _ = env.reset(seed=1)
    assert np.array_equal(again["depth"], observation["depth"])
    env.close()


def test_house_env_passes_the_checker_and_its_furniture_fills_the_slots():
    env = gymnasium.make("hiprl/House-v0", house="house-unseen-3", width=32, height=32,
                         observations=("rgb", "depth", "segmentation"))
    check_env(env.unwrapped, skip_render_check=True)
    house = env.unwrapped
    _, info = house.reset(seed=0)
    assert info["object_ids"] == tuple(o.object_id for o in house.sim.layout.objects)
    assert len(info["object_ids"]) <= MAX_OBJECT_SLOTS
    _, _, _, _, info = house.step(5)  # OpenObject on the first piece of furniture: houses have nothing to open
    assert not info["success"] and info["error"] in ("not openable", "not visible", "out of reach")
    env.close()


def test_show_writes_pngs(tmp_path):
    assert show(["FloorPlan4", "--seed", "0", "--out", str(tmp_path), "--size", "48", "--openings", "1"]) == 0
    assert {"start.png", "map.png"} <= {p.name for p in tmp_path.iterdir()}
