"""The Meta-Controller network's shapes per task and controller set, and its answer loss."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from hiprl.learning.a3c import A3CConfig, RolloutStep, rollout_loss
from hiprl.learning.environment import MetaObservation
from hiprl.learning.network import ANSWERS, MetaControllerNetwork, NetworkConfig, observation_inputs
from hiprl.learning.vocabulary import default_vocabulary

CONTROLLER_SETS = [
    ("planner", "explorer", "scanner", "stopper"),
    ("planner", "explorer", "stopper"),  # an ablation without the Scanner
]


def _network(actions, answer_head: bool, map_channels: int = 25) -> MetaControllerNetwork:
    config = NetworkConfig(actions=actions, vocabulary_size=len(default_vocabulary()), map_channels=map_channels,
                           answer_head=answer_head, image_size=32, feature_dim=5)
    return MetaControllerNetwork(config)


def _observation(map_shape=(25, 14, 9), text="How many mugs are in the room?") -> MetaObservation:
    rng = np.random.default_rng(0)
    return MetaObservation(rng.random(map_shape, dtype=np.float32), text,
                           rng.integers(0, 256, (32, 32, 3), dtype=np.uint8), rng.random(5, dtype=np.float32))


@pytest.mark.parametrize("actions", CONTROLLER_SETS)
@pytest.mark.parametrize("task", ["iqa", "vsp"])
def test_output_shapes_follow_task_and_controller_set(task, actions):
    network = _network(actions, answer_head=task == "iqa")
    text = "Is there a mug in the fridge?" if task == "iqa" else "Put a mug in the sink."
    out = network(observation_inputs(_observation(text=text), default_vocabulary()), network.initial_hidden())
    assert out.policy_logits.shape == (1, len(actions))
    assert out.value.shape == (1,)
    assert out.hidden.shape == (1, network.config.image_gru_dim)
    if task == "iqa":
        assert out.answer_logits.shape == (1, len(ANSWERS))
    else:
        assert out.answer_logits is None


def test_rooms_of_any_size_share_one_network():
    """The map branch sums over space, so rooms with differently sized grids fit."""
    network = _network(CONTROLLER_SETS[0], answer_head=True)
    for shape in [(25, 10, 10), (25, 23, 7)]:
        out = network(observation_inputs(_observation(shape), default_vocabulary()), network.initial_hidden())
        assert out.policy_logits.shape == (1, 4)


def test_map_branch_counts_objects():
    """No attention on the map: one more object in the map changes the features even when
    the rest of the map is identical (a softmax-weighted average would hide a count)."""
    network = _network(CONTROLLER_SETS[0], answer_head=True)
    vocabulary = default_vocabulary()
    one, two = _observation(), _observation()
    one.object_map[:] = 0
    two.object_map[:] = 0
    one.object_map[12, 3, 3] = 1.0
    two.object_map[12, 3, 3] = 1.0
    two.object_map[12, 8, 5] = 1.0
    a = network(observation_inputs(one, vocabulary), network.initial_hidden())
    b = network(observation_inputs(two, vocabulary), network.initial_hidden())
    assert not torch.allclose(a.answer_logits, b.answer_logits)


def test_image_gru_carries_context_across_steps():
    network = _network(CONTROLLER_SETS[0], answer_head=False)
    inputs = observation_inputs(_observation(), default_vocabulary())
    first = network(inputs, network.initial_hidden())
    second = network(inputs, first.hidden)
    assert not torch.allclose(first.policy_logits, second.policy_logits)


def test_answer_loss_touches_only_the_last_state():
    logits = [torch.zeros(1, len(ANSWERS), requires_grad=True) for _ in range(3)]
    steps = [RolloutStep(log_prob=torch.tensor(-1.0), entropy=torch.tensor(1.0), value=torch.tensor(0.0),
                         reward=0.0, answer_logits=l) for l in logits]
    terms = rollout_loss(steps, bootstrap=0.0, true_answer=ANSWERS.index("yes"), config=A3CConfig())
    terms.total.backward()
    assert logits[0].grad is None and logits[1].grad is None
    assert logits[2].grad is not None and logits[2].grad[0, ANSWERS.index("yes")] < 0


def test_no_answer_loss_before_the_episode_ends():
    logits = torch.zeros(1, len(ANSWERS), requires_grad=True)
    steps = [RolloutStep(torch.tensor(-1.0), torch.tensor(1.0), torch.tensor(0.0), 0.0, logits)]
    terms = rollout_loss(steps, bootstrap=0.5, true_answer=None, config=A3CConfig())
    assert terms.answer is None


def test_n_step_returns_bootstrap_from_the_value():
    values = [torch.tensor(0.0, requires_grad=True) for _ in range(2)]
    steps = [RolloutStep(torch.tensor(0.0), torch.tensor(0.0), v, r, None) for v, r in zip(values, [1.0, 2.0])]
    config = A3CConfig(discount=0.5)
    terms = rollout_loss(steps, bootstrap=4.0, true_answer=None, config=config)
    # returns: step 1: 2 + 0.5 * 4 = 4; step 0: 1 + 0.5 * 4 = 3; values are 0
    assert terms.value.item() == pytest.approx(0.5 * (3.0 ** 2 + 4.0 ** 2))


def test_config_rejects_a_single_action():
    with pytest.raises(ValueError, match="at least two actions"):
        NetworkConfig(actions=("stopper",), vocabulary_size=10, map_channels=3, answer_head=False)


def test_vocabulary_knows_every_word_of_every_question_and_task():
    templates = pytest.importorskip("hiprl.tasks.templates")
    vsp = pytest.importorskip("hiprl.tasks.vsp")
    from hiprl.learning.vocabulary import UNKNOWN
    from hiprl.ontology import IQUAD_RECEPTACLE_CLASSES, SMALL_OBJECT_CLASSES

    vocabulary = default_vocabulary()
    texts = [templates.render(t, o, c) for group in templates.load_templates().values() for t in group
             for o in SMALL_OBJECT_CLASSES for c in IQUAD_RECEPTACLE_CLASSES if templates.template_fits(t, o)]
    texts += [vsp.task_text(o, target) for o, target in vsp.TASK_PAIRS]
    unknown = vocabulary.words.index(UNKNOWN)
    assert texts and all(unknown not in vocabulary.encode(text) for text in texts)
