"""The learned agents' environments in the real MuJoCo kitchen: one short episode each."""

from __future__ import annotations

import numpy as np
import pytest

from hiprl.controllers import NavigationConfig
from hiprl.controllers.acting import Actor
from hiprl.learning.hierarchical_env import HierarchicalEnv
from hiprl.learning.kitchen_env import MAP_CHANNELS
from hiprl.learning.learning_only import PRIMITIVE_ACTIONS, STOP, LearningOnlyEnv
from hiprl.perception import GroundTruthDetector
from hiprl.planning import get_planner
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.tasks import vsp_episodes


@pytest.fixture(scope="module")
def room():
    episode = vsp_episodes("train", count=1)[0]
    return episode, KitchenSimulator(episode.scene, 96, 96)


def test_hierarchical_episode_in_a_real_room(room):
    episode, sim = room
    env = HierarchicalEnv(lambda scene: sim, GroundTruthDetector(), NavigationConfig(mode="gt"),
                          get_planner("fast_downward"))
    observation = env.reset(episode)
    assert observation.object_map.shape[0] == MAP_CHANNELS and observation.image.shape == (64, 64, 3)
    assert observation.image.std() > 0  # a rendered view, not a blank
    steps = 0
    for controller in ("scanner", "planner"):
        observation, reward, done, info = env.step(env.actions.index(controller))
        steps += info["primitive_steps"]
        assert not done and reward < 0
    _, reward, done, info = env.step(env.actions.index("stopper"))
    outcome = info["outcome"]
    assert done and outcome.ended_by == "stopper" and outcome.learner_steps == 3
    assert outcome.primitive_steps == steps >= 12  # the scan alone turns 12 times
    assert reward == pytest.approx((1.0 if outcome.success else -1.0) - 0.02)


def test_learning_only_acts_one_primitive_at_a_time_and_stops(room):
    episode, sim = room
    env = LearningOnlyEnv(lambda scene: sim, GroundTruthDetector(), NavigationConfig(mode="gt"),
                          get_planner("fast_downward"))
    observation = env.reset(episode)
    assert observation.features.shape == (env.feature_dim,)
    _, _, done, info = env.step(PRIMITIVE_ACTIONS.index("RotateLeft"))
    assert not done and info["primitive_steps"] == 1
    _, _, done, info = env.step(PRIMITIVE_ACTIONS.index("PutObject"))  # nothing held: no action taken
    assert not done and info["primitive_steps"] == 0 and not env.last_success
    _, _, done, info = env.step(PRIMITIVE_ACTIONS.index(STOP))
    assert done and info["outcome"].ended_by == "stopper" and not info["outcome"].success
    assert info["outcome"].primitive_steps == 1


def test_learning_only_shapes_seeing_the_object_once(room):
    episode, sim = room
    env = LearningOnlyEnv(lambda scene: sim, GroundTruthDetector(), NavigationConfig(mode="gt"),
                          get_planner("fast_downward"))
    env.reset(episode)
    rng = np.random.default_rng(0)
    bonuses = []
    for _ in range(40):
        _, reward, _, _ = env.step(int(rng.integers(5)))  # navigation actions only
        bonuses.append(reward + env.config.rewards.time_penalty)
    assert sum(b > 0 for b in bonuses) <= 1
    assert env.seen_target == any(b > 0 for b in bonuses)


def test_the_network_sees_the_last_looks_picture_or_a_fresh_render_of_the_same_view(room):
    """`Actor.view` hands back the latest observation instead of rendering again: its RGB must
    be the picture a fresh render of the same state gives, after a look that rendered other
    modalities with it and after the visibility renders of `metadata()`."""
    episode, sim = room
    actor = Actor(sim, 10)
    actor.reset(episode.seed)
    looked = actor.observe(("depth", "segmentation", "rgb"))
    sim.metadata()
    assert actor.view(("rgb",)) is looked
    assert np.array_equal(looked.rgb, sim.observe(("rgb",)).rgb)
    actor.step("RotateLeft")  # an action: the next view is rendered afresh
    turned = actor.view(("rgb",))
    assert turned is not looked and not np.array_equal(turned.rgb, looked.rgb)
    assert np.array_equal(turned.rgb, sim.observe(("rgb",)).rgb)
