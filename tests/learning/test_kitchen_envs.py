"""The hierarchical environment over the real direct controllers and knowledge state, in
the controllers' ray-cast stand-in kitchen (tests/controllers/fake_kitchen.py)."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "controllers"))
from fake_kitchen import FakeKitchen

from hiprl.controllers import NavigationConfig
from hiprl.errors import ConfigError
from hiprl.learning.environment import RewardConfig
from hiprl.learning.hierarchical_env import HierarchicalConfig, HierarchicalEnv
from hiprl.learning.kitchen_env import MAP_CHANNELS, EpisodeConfig
from hiprl.learning.network import ANSWERS
from hiprl.learning.task_interface import task_interface
from hiprl.perception import GroundTruthDetector
from hiprl.planning import get_planner
from hiprl.sim.layout import load_layout
from hiprl.tasks.iqa import IQAEpisode

SCENE = "FloorPlan1"
YES, NO = ANSWERS.index("yes"), ANSWERS.index("no")



class PaintedKitchen(FakeKitchen):
    """The stand-in kitchen with an RGB view, which the network reads: the pose's heading and
    horizon as a colour (cheap, and it changes as the agent turns)."""

    def observe(self, modalities=()):
        observation = super().observe(tuple(m for m in modalities if m != "rgb"))
        if "rgb" in modalities:
            colour = (self.pose.rotation // 90 * 60, (self.pose.horizon + 30) * 2, 128)
            observation.rgb = np.broadcast_to(np.array(colour, dtype=np.uint8), (24, 24, 3)).copy()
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


MUG_IN_ROOM = IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, True)
NO_MUG_IN_ROOM = IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, False)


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
    iqa, eqa = task_interface("iqa"), task_interface("eqa")
    for value in (True, False, 0, 1, 2, 3):
        assert iqa.answer_value(iqa.answer_index(value)) == value
        assert type(iqa.answer_value(iqa.answer_index(value))) is type(value)
    for value in ("red", "kitchen", "sofa"):  # a colour, a room type, a furniture class
        assert eqa.answer_value(eqa.answer_index(value)) == value


COUNTER = next(r for r in load_layout(SCENE).receptacles if r.iquad_type == "TableTop" and r.capacity > 0
               and r.opening_pose is not None and r.object_id.startswith("CounterTop|-00.08"))


@dataclass(frozen=True)
class MugOnCounterFactory:
    """The easiest configuration: the agent faces a counter; a mug is on it (yes) or nowhere (no).
    Knowing the answer takes one look, which the environment's first detection gives."""

    controllers: tuple[str, ...] = ("explorer", "stopper")

    def make_env(self, worker: int) -> HierarchicalEnv:
        holder: dict[str, PaintedKitchen] = {}
        episode = EpisodeConfig(max_steps=60, image_size=16,
                                rewards=RewardConfig(success=1.0, failure=-1.0, time_penalty=0.05))
        env = HierarchicalEnv(lambda scene: holder["sim"], GroundTruthDetector(), NavigationConfig(mode="gt"),
                              get_planner("fast_downward"),
                              HierarchicalConfig(controllers=self.controllers, max_hierarchical_steps=3, episode=episode))
        reset = env.reset

        def reset_with_room(question: IQAEpisode):
            holder["sim"] = PaintedKitchen(SCENE, contents={"Mug|1": COUNTER.object_id} if question.answer else {},
                                           start=COUNTER.opening_pose)
            return reset(question)

        env.reset = reset_with_room
        return env

    def episode(self, worker: int, index: int) -> IQAEpisode:
        mug = bool(np.random.default_rng([worker, index]).integers(2))
        return IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, mug)


def _mean_return(env, choose, episodes) -> float:
    total = 0.0
    for question in episodes:
        observation, done = env.reset(question), False
        while not done:
            action, answer = choose(observation)
            observation, reward, done, _ = env.step(action, answer)
            total += reward
    return total / len(episodes)


def test_a_tiny_training_run_beats_a_random_policy(tmp_path):
    from hiprl.learning.a3c import A3CConfig, train
    from hiprl.learning.network import NetworkConfig
    from hiprl.learning.policy import load_policy
    from hiprl.learning.vocabulary import default_vocabulary

    factory = MugOnCounterFactory()
    env = factory.make_env(0)
    network = NetworkConfig(actions=env.actions, vocabulary_size=len(default_vocabulary()), map_channels=MAP_CHANNELS,
                            answer_head=True, feature_dim=env.feature_dim, image_size=16, map_conv_channels=(8,),
                            image_conv_channels=(8,), word_dim=8, text_dim=8, attention_dim=8, image_gru_dim=8,
                            hidden_dim=32)
    config = A3CConfig(total_steps=200, workers=1, rollout_steps=2, learning_rate=5e-3, log_every=10,
                       checkpoint_every=1000, progress=False)
    # Rollouts of 2 steps in episodes of up to 3: some updates carry no answer loss.
    result = train(network, default_vocabulary(), config, factory, tmp_path, task="iqa")

    episodes = [factory.episode(1, i) for i in range(16)]
    policy = load_policy(result.checkpoint, task="iqa")

    def trained(observation):
        if observation.features[:len(env.actions)].sum() == 0:  # an episode's first state
            policy.reset()
        decision = policy.act(observation)
        return decision.action, decision.answer

    rng = np.random.default_rng(0)
    untrained = _mean_return(env, lambda _: (int(rng.integers(len(env.actions))), int(rng.integers(len(ANSWERS)))),
                             episodes)
    learned = _mean_return(env, trained, episodes)
    assert learned > untrained + 0.25, (learned, untrained, result.curve)


def test_the_scripted_sequence_scans_plans_and_stops_once_the_goal_holds():
    from hiprl.learning.imitation import ScriptedMetaController, demonstrate

    env, _ = _environment({"Mug|1": CABINET.object_id})
    demo = demonstrate(env, ScriptedMetaController(env), MUG_IN_ROOM)
    assert [env.actions[a] for a in demo.actions] == ["scanner", "planner", "stopper"]
    assert demo.outcome.success and demo.outcome.answer == "yes"
    assert demo.returns(1.0)[0] == pytest.approx(sum(demo.rewards)) == pytest.approx(1.0 - 3 * 0.05)
    # An ablation's missing controller is left out of the sequence.
    ablated, _ = _environment({}, controllers=("planner", "explorer", "stopper"))
    teacher = ScriptedMetaController(ablated, rounds=1)
    assert teacher.sequence == ["planner", "explorer", "planner"]


def test_cloning_the_scripted_sequence_makes_the_network_follow_it():
    from hiprl.learning.imitation import (
        ImitationConfig,
        ScriptedMetaController,
        clone,
        collect_demonstrations,
    )
    from hiprl.learning.network import MetaControllerNetwork, NetworkConfig
    from hiprl.learning.policy import Policy
    from hiprl.learning.vocabulary import default_vocabulary

    factory = MugOnCounterFactory(controllers=("planner", "explorer", "scanner", "stopper"))
    demonstrations = collect_demonstrations(factory, ScriptedMetaController, count=6)
    assert [d.outcome.true_answer for d in demonstrations] == [
        YES if factory.episode(0, i).answer else NO for i in range(6)]
    env = factory.make_env(0)
    config = NetworkConfig(actions=env.actions, vocabulary_size=len(default_vocabulary()), map_channels=MAP_CHANNELS,
                           answer_head=True, feature_dim=env.feature_dim, image_size=16, map_conv_channels=(8,),
                           image_conv_channels=(8,), word_dim=8, text_dim=8, attention_dim=8, image_gru_dim=8,
                           hidden_dim=32)
    torch.manual_seed(0)
    network = MetaControllerNetwork(config)
    history = clone(network, default_vocabulary(), demonstrations,
                    ImitationConfig(episodes=6, epochs=30, learning_rate=3e-3), discount=0.99)
    assert history[-1]["policy_loss"] < history[0]["policy_loss"] / 4
    assert history[-1]["agreement"] == 1.0
    policy = Policy(network, default_vocabulary(), task="iqa", kind="hiprl", greedy=True)
    for demo in demonstrations:
        policy.reset()
        chosen = [policy.act(observation) for observation in demo.observations]
        assert [d.action for d in chosen] == demo.actions
        assert chosen[-1].answer == demo.outcome.true_answer
