"""Navigator, Scanner and Explorer on the stand-in kitchen (tests/controllers/fake_kitchen.py)."""

import numpy as np
import pytest
from fake_kitchen import FakeKitchen

from hiprl.controllers import Actor, Explorer, NavigationConfig, Navigator, Observer, Scanner
from hiprl.knowledge import FREE, OCCUPIED, UNKNOWN, GridFrame, KnowledgeState
from hiprl.perception import DetectionFusion, GroundTruthDetector
from hiprl.sim.types import AgentPose

SCENE = "FloorPlan1"


def controllers(mode: str, budget: int = 1000):
    sim = FakeKitchen(SCENE)
    actor = Actor(sim, budget)
    actor.reset(0)
    frame = GridFrame.around(sim.layout.floor, margin=4)
    knowledge = KnowledgeState(frame)
    navigator = Navigator(knowledge.view, knowledge.claim_space(), actor, NavigationConfig(mode=mode),
                          sim.intrinsics, true_grid=frame.grid_of_cells(sim.layout.floor))
    observer = Observer(actor, GroundTruthDetector(), DetectionFusion(knowledge.view, knowledge.claim_detections()),
                        navigator)
    return sim, actor, knowledge.view, navigator, observer


@pytest.fixture(scope="module")
def explored():
    """A scan and a few explorations with the mapped Navigator."""
    sim, actor, view, navigator, observer = controllers("mapped")
    Scanner(actor, observer).run()
    explorer = Explorer(view, actor, navigator, observer)
    seen = [int(view.space.seen.sum())]
    results = []
    for _ in range(4):
        results.append(explorer.run())
        seen.append(int(view.space.seen.sum()))
    return sim, actor, view, (results, seen)


def test_scanner_makes_three_turns_and_detects_at_every_stop():
    sim, actor, view, _navigator, observer = controllers("gt")
    start = actor.pose
    result = Scanner(actor, observer).run()
    assert result.status == "done"
    assert observer.calls == 12
    # 12 turns, plus the horizon moves 0 -> 30 -> 0 -> -30 (one LookDown, two LookUps).
    assert result.steps == sim.steps == 12 + 3
    assert (actor.pose.x, actor.pose.z, actor.pose.rotation) == (start.x, start.z, start.rotation)
    assert len(view.receptacles()) > 5


def test_mapped_free_space_agrees_with_the_true_grid_where_observed(explored):
    sim, _, view, _ = explored
    frame = view.space.frame
    truth = frame.grid_of_cells(sim.layout.floor)
    cells = view.space.cells
    # What the map calls occupied is furniture or wall, almost always.
    occupied = cells == OCCUPIED
    assert occupied.sum() > 30
    assert (truth[occupied] == OCCUPIED).mean() > 0.95
    # Reachable floor it has seen it calls free, almost always. (The converse is weaker: floor
    # between the furniture and the reachable grid looks free but the data's grid excludes it.)
    reachable_seen = (truth == FREE) & (cells != UNKNOWN)
    assert reachable_seen.sum() > 0.5 * (truth == FREE).sum()
    assert (cells[reachable_seen] == FREE).mean() > 0.95


def test_explorer_goes_somewhere_new_and_sees_more(explored):
    _, _, view, (results, seen) = explored
    assert any(r.status == "done" and r.steps > 0 for r in results)
    assert len({(p.cell, p.rotation) for p in view.space.visited}) >= 3
    assert seen[-1] > seen[0]  # after a full scan, every exploration that arrives adds views


def test_navigator_replans_around_unmapped_obstacles():
    sim, actor, _view, navigator, _observer = controllers("mapped")
    goal_spec = max(sim.layout.receptacles, key=lambda r: abs(r.opening_pose.x - actor.pose.x)
                    + abs(r.opening_pose.z - actor.pose.z))
    result = navigator.go_to(goal_spec.opening_pose)
    assert result.arrived, result
    assert actor.pose == goal_spec.opening_pose


def test_gt_navigation_takes_the_shortest_path():
    sim, actor, _view, navigator, _observer = controllers("gt")
    target = sim.layout.receptacles[0].opening_pose
    planned = len(navigator.path_to(target))
    result = navigator.go_to(target)
    assert result.arrived and result.steps == planned == sim.steps
    assert actor.pose == target


def test_distance_table_matches_walked_paths():
    sim, actor, _view, navigator, _observer = controllers("gt")
    poses = [actor.pose] + [r.opening_pose for r in sim.layout.receptacles[:4]]
    table = navigator.distances(poses)
    assert (np.diag(table) == 0).all()
    for j, pose in enumerate(poses[1:], start=1):
        assert table[0, j] == len(navigator.path_to(pose))


def test_an_unreachable_pose_is_a_result_not_an_error():
    _sim, _actor, _view, navigator, _observer = controllers("gt")
    wall = AgentPose(x=100.0, z=100.0, rotation=0, horizon=0)
    result = navigator.go_to(wall)
    assert not result.arrived and result.steps == 0
