"""Mapping and walking with estimated depth (the learned network's, `depth_relative_error` > 0),
on the stand-in kitchen (tests/controllers/fake_kitchen.py): its error must neither put walls on
the floor nor wall the agent in."""

from dataclasses import dataclass

from fake_kitchen import FakeKitchen

from hiprl.controllers import Actor, NavigationConfig, Navigator
from hiprl.knowledge import FREE, OCCUPIED, GridFrame, KnowledgeState

SCENE = "FloorPlan1"


@dataclass(frozen=True)
class ShortDepth:
    """The depth camera's depth, seen `factor` times as far (a network that sees the room
    short), claiming `depth_relative_error`."""

    factor: float = 0.9
    depth_relative_error: float = 0.1
    depth_modalities: tuple[str, ...] = ("depth",)

    def depth(self, observation, intrinsics):
        return observation.depth * self.factor


def mapped_navigator(depth):
    sim = FakeKitchen(SCENE)
    actor = Actor(sim, 400)
    actor.reset(0)
    frame = GridFrame.around(sim.layout.floor, margin=4)
    knowledge = KnowledgeState(frame)
    navigator = Navigator(knowledge.view, knowledge.claim_space(), actor, NavigationConfig(mode="mapped"),
                          sim.intrinsics, depth=depth)
    return sim, actor, knowledge.view, navigator


def false_obstacles(depth) -> int:
    """Reachable cells mapped occupied after views all round the start, looking level and down."""
    sim, actor, view, navigator = mapped_navigator(depth)
    for _ in range(4):
        for look in ("LookDown", "LookUp"):
            navigator.observe(actor.observe(depth.depth_modalities))
            actor.step(look)
        actor.step("RotateRight")
    truth = view.space.frame.grid_of_cells(sim.layout.floor)
    return int(((view.space.cells == OCCUPIED) & (truth == FREE)).sum())


def test_the_depths_error_widens_the_maps_height_tests():
    # Depth 10% short lifts floor points about 0.15 m, an obstacle's height: believed exact,
    # it walls floor in; allowed for, far less of it.
    exact_belief = false_obstacles(ShortDepth(depth_relative_error=0.0))
    allowed_for = false_obstacles(ShortDepth(depth_relative_error=0.1))
    assert exact_belief > 10
    assert allowed_for <= exact_belief / 3
