import os
import subprocess
import sys
from collections import Counter

import pytest
from task_scenes import obj, scene

from hiprl.ontology import CAN_CONTAIN, OPENABLE_CLASSES
from hiprl.sim import KitchenSimulator
from hiprl.sim.layout import TEST_SCENES, TRAIN_SCENES, load_layout
from hiprl.sim.spawn import spawn_objects
from hiprl.tasks import QUESTION_TYPES, iqa_answer, iqa_episodes, vsp_episodes, vsp_success
from hiprl.tasks.iqa import CONTAINS_CLASSES
from hiprl.tasks.splits import SEED_POOL_SIZE, SPLITS
from hiprl.tasks.vsp import TASK_PAIRS

ROOMS = {"train": set(TRAIN_SCENES), "seen": set(TRAIN_SCENES), "unseen": set(TEST_SCENES)}


def spawned_metadata(scene_name: str, seed: int):
    """The SceneMetadata of a freshly spawned room, built straight from the spawner's output."""
    layout = load_layout(scene_name)
    receptacles = [obj(spec.object_id, spec.iquad_type, receptacle=True, object_type=spec.object_type,
                       openable=spec.iquad_type in OPENABLE_CLASSES) for spec in layout.receptacles]
    small = [obj(item.object_id, item.object_type, item.parent) for item in spawn_objects(layout, seed)]
    return scene(*receptacles, *small)


@pytest.fixture(scope="module")
def unseen_iqa():
    return iqa_episodes("unseen")


@pytest.fixture(scope="module")
def seen_iqa():
    return iqa_episodes("seen")


def test_iqa_splits_have_iquads_sizes_per_type(unseen_iqa, seen_iqa):
    assert Counter(e.type for e in unseen_iqa) == {kind: 640 for kind in QUESTION_TYPES}
    assert Counter(e.type for e in seen_iqa) == {kind: 800 for kind in QUESTION_TYPES}
    # The training split's 25,600 per type are generated in the benchmark, not here.
    with pytest.raises(ValueError, match="has 25600 episodes; asked for 25601"):
        iqa_episodes("train", "counting", count=25_601)
    with pytest.raises(ValueError, match="has 76800 episodes"):
        iqa_episodes("train", count=76_801)


def test_answers_are_balanced_per_type(unseen_iqa, seen_iqa):
    for episodes in (unseen_iqa, seen_iqa, iqa_episodes("train", count=1200)):
        per_type = len(episodes) // 3
        answers = {kind: Counter(e.answer for e in episodes if e.type == kind) for kind in QUESTION_TYPES}
        assert answers["existence"] == {True: per_type // 2, False: per_type // 2}
        assert answers["contains"] == {True: per_type // 2, False: per_type // 2}
        assert answers["counting"] == {n: per_type // 4 for n in range(4)}


def test_answers_are_the_spawned_rooms_true_answers(unseen_iqa):
    for episode in unseen_iqa[::7]:
        answer = iqa_answer(episode.question, spawned_metadata(episode.scene, episode.seed))
        assert answer == episode.answer and type(answer) is type(episode.answer)


def test_questions_ask_what_iquad_asks(unseen_iqa):
    for episode in unseen_iqa:
        if episode.type == "contains":
            assert episode.container in CONTAINS_CLASSES
            assert episode.object in CAN_CONTAIN[episode.container]
        else:
            assert episode.container is None
    assert {e.type for e in unseen_iqa[:3]} == set(QUESTION_TYPES)


@pytest.mark.parametrize("split", ["train", "seen", "unseen"])
def test_episodes_stay_in_their_split(split):
    episodes = iqa_episodes(split, count=300) + vsp_episodes(split, count=300)
    assert {e.scene for e in episodes} <= ROOMS[split]
    base = SPLITS[split].seed_base
    assert all(base <= e.seed < base + SEED_POOL_SIZE for e in episodes)


def test_seen_room_episodes_use_other_seeds_than_training():
    train = {(e.scene, e.seed) for e in iqa_episodes("train", count=3000)}
    assert not train & {(e.scene, e.seed) for e in iqa_episodes("seen") + vsp_episodes("seen")}


def test_generation_is_deterministic_and_prefix_stable(unseen_iqa):
    assert iqa_episodes("unseen", count=60) == unseen_iqa[:60]
    assert iqa_episodes("unseen", "contains", count=20) == [e for e in unseen_iqa if e.type == "contains"][:20]
    assert vsp_episodes("unseen", count=50) == vsp_episodes("unseen")[:50]
    assert iqa_episodes("unseen", count=30, seed=1) != unseen_iqa[:30]


def test_vsp_tasks_are_possible_and_not_already_done():
    unseen, seen = vsp_episodes("unseen"), vsp_episodes("seen")
    assert (len(unseen), len(seen)) == (640, 800)
    with pytest.raises(ValueError, match="has 25200 episodes"):
        vsp_episodes("train", count=25_201)
    for task in unseen + seen[::5]:
        assert (task.object, task.target) in TASK_PAIRS
        layout = load_layout(task.scene)
        spawned = spawn_objects(layout, task.seed)
        target_ids = {spec.object_id for spec in layout.receptacles if spec.iquad_type == task.target}
        assert target_ids, task
        assert any(item.object_type == task.object for item in spawned), task
        assert not any(item.object_type == task.object and item.parent in target_ids for item in spawned), task
        held = Counter(item.parent for item in spawned)
        assert any(held[spec.object_id] < spec.capacity for spec in layout.receptacles
                   if spec.object_id in target_ids), f"no free slot in any target of {task}"
    assert {target for _, target in {(t.object, t.target) for t in unseen}} == {t for _, t in TASK_PAIRS}


@pytest.mark.parametrize(
    ("call", "message"),
    [(lambda: iqa_episodes("test"), "unknown split"), (lambda: iqa_episodes("seen", "color"), "question type"),
     (lambda: vsp_episodes("seen", count=-1), "asked for -1"), (lambda: vsp_episodes("seen", seed=-2), "seed")],
)
def test_bad_arguments_are_one_line_errors(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_the_simulators_scene_agrees_with_generation():
    for room in TEST_SCENES:
        simulator = KitchenSimulator(room)
        for episode in [e for e in iqa_episodes("unseen", count=120) if e.scene == room][:3]:
            simulator.reset(episode.seed)
            assert iqa_answer(episode, simulator.metadata()) == episode.answer
        for task in [t for t in vsp_episodes("unseen", count=60) if t.scene == room][:1]:
            simulator.reset(task.seed)
            assert not vsp_success(task, simulator.metadata())
        simulator.close()


def test_generation_does_not_depend_on_the_process(unseen_iqa):
    script = "from hiprl.tasks import iqa_episodes; print(repr(iqa_episodes('unseen', count=12)))"
    outputs = {
        subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True,
                       env={**os.environ, "PYTHONHASHSEED": hash_seed}).stdout.strip()
        for hash_seed in ("1", "2")
    }
    assert outputs == {repr(unseen_iqa[:12])}
