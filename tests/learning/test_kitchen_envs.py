"""The hierarchical environment over the real direct controllers and knowledge state, in
the controllers' ray-cast stand-in kitchen (tests/controllers/fake_kitchen.py)."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "controllers"))
from fake_kitchen import FakeKitchen  # noqa: E402

from hiprl.controllers import NavigationConfig  # noqa: E402
from hiprl.errors import ConfigError  # noqa: E402
from hiprl.learning.environment import RewardConfig  # noqa: E402
from hiprl.learning.hierarchical_env import HierarchicalConfig, HierarchicalEnv  # noqa: E402
from hiprl.learning.kitchen_env import MAP_CHANNELS, EpisodeConfig, answer_index, answer_value  # noqa: E402
from hiprl.learning.network import ANSWERS  # noqa: E402
from hiprl.perception import GroundTruthDetector  # noqa: E402
from hiprl.planning import get_planner  # noqa: E402
from hiprl.sim.layout import load_layout  # noqa: E402

SCENE = "FloorPlan1"
YES, NO = ANSWERS.index("yes"), ANSWERS.index("no")


@dataclass(frozen=True)
class Question:
    scene: str
    seed: int
    question: str
    type: str
    object: str
    container: str | None
    answer: object


class PaintedKitchen(FakeKitchen):
    """The stand-in kitchen with an RGB view (its depth as grey), which the network reads."""

    def observe(self, modalities=()):
        wanted = tuple(modalities)
        observation = super().observe(wanted + ("depth",) if "rgb" in wanted else wanted)
        if "rgb" in wanted:
            grey = (255 * np.clip(observation.depth / 5.0, 0, 1)).astype(np.uint8)
            observation.rgb = np.repeat(grey[..., None], 3, axis=2)
        return observation


CABINET = next(r for r in load_layout(SCENE).receptacles if r.iquad_type == "Cabinet" and r.capacity > 0)


def _environment(contents: dict[str, str], **changes) -> tuple[HierarchicalEnv, PaintedKitchen]:
    sim = PaintedKitchen(SCENE, contents=contents, start=CABINET.opening_pose)
    episode = EpisodeConfig(max_steps=changes.pop("max_steps", 300), image_size=32,
                            rewards=RewardConfig(success=1.0, failure=-1.0, time_penalty=0.05))
    config = HierarchicalConfig(episode=episode, **changes)
    env = HierarchicalEnv(lambda scene: sim, GroundTruthDetector(), NavigationConfig(mode="gt"),
                          get_planner("fast_downward"), config)
    return env, sim


MUG_IN_ROOM = Question(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, True)
NO_MUG_IN_ROOM = Question(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, False)


def test_observation_has_the_map_channels_text_image_and_features():
    env, _ = _environment({"Mug|1": CABINET.object_id})
    observation = env.reset(MUG_IN_ROOM)
    assert observation.object_map.shape[0] == MAP_CHANNELS == env.map_channels
    assert observation.image.shape == (32, 32, 3) and observation.image.dtype == np.uint8
    assert observation.features.shape == (env.feature_dim,)
    assert observation.text == MUG_IN_ROOM.question


def test_planner_then_stopper_answers_and_is_rewarded():
    env, _ = _environment({"Mug|1": CABINET.object_id})
    env.reset(MUG_IN_ROOM)
    _, reward, done, info = env.step(env.actions.index("planner"), YES)
    assert not done and reward == pytest.approx(-0.05)
    assert info["status"] == "goal_reached" and info["primitive_steps"] > 0
    observation, reward, done, info = env.step(env.actions.index("stopper"), YES)
    assert done and info["outcome"].success and info["outcome"].ended_by == "stopper"
    assert reward == pytest.approx(1.0 - 0.05)
    assert info["outcome"].true_answer == YES and info["outcome"].learner_steps == 2
    # The rule-based Answerer's reading (a feature) says yes once the mug was found.
    reading = observation.features[-len(ANSWERS) - 3:-3]
    assert reading[YES] == 1.0


def test_a_wrong_answer_is_penalised():
    env, _ = _environment({})
    env.reset(NO_MUG_IN_ROOM)
    _, reward, done, info = env.step(env.actions.index("stopper"), YES)
    assert done and not info["outcome"].success and reward == pytest.approx(-1.0 - 0.05)


def test_the_primitive_budget_ends_the_episode():
    env, _ = _environment({}, max_steps=10)
    env.reset(NO_MUG_IN_ROOM)
    _, _, done, info = env.step(env.actions.index("scanner"), NO)
    assert done and info["outcome"].ended_by == "step_budget" and info["outcome"].primitive_steps == 10
    assert info["outcome"].success  # no mug anywhere, and the answer given was no


def test_an_ablation_drops_a_controller():
    env, _ = _environment({}, controllers=("planner", "explorer", "stopper"))
    env.reset(MUG_IN_ROOM)
    assert env.actions == ("planner", "explorer", "stopper")
    assert env.reset(MUG_IN_ROOM).features.shape == (env.feature_dim,)
    with pytest.raises(ConfigError, match="stopper"):
        HierarchicalConfig(controllers=("planner", "explorer"))


def test_answers_round_trip_through_the_answer_head_classes():
    for value in (True, False, 0, 1, 2, 3):
        assert answer_value(answer_index(value)) == value
        assert type(answer_value(answer_index(value))) is type(value)
