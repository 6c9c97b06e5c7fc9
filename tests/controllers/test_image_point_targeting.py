"""Acting on what a detector without ids believes (a learned detector's case), on the stand-in
kitchen (tests/controllers/fake_kitchen.py): interaction poses chosen on the map, targets named
by image points, and the simulator's replies used."""

import math
from dataclasses import replace

import numpy as np
from fake_kitchen import FakeKitchen

from hiprl.controllers import NavigationConfig, PlannerOnlyAgent
from hiprl.controllers.planner import MAP_POSE_ATTEMPTS, MapCells, interaction_pose_near
from hiprl.knowledge import FREE, OCCUPIED, Box3D, GridFrame, KnowledgeState
from hiprl.perception import GroundTruthDetector
from hiprl.planning import CloseObject, FastDownwardPlanner, OpenObject, PickupObject
from hiprl.sim.layout import load_layout
from hiprl.sim.types import FIELD_OF_VIEW, AgentPose
from hiprl.tasks.vsp import VSPEpisode

SCENE = "FloorPlan1"
FAST = FastDownwardPlanner(search="lazy_greedy([ff()], preferred=[ff()])")


class IdlessDetector(GroundTruthDetector):
    """GT masks and depth, but no simulator ids: fusion cannot use the layout's interaction
    poses, and interactions must name their targets by image point."""

    def detect(self, observation, intrinsics):
        return [replace(d, instance_id=None) for d in super().detect(observation, intrinsics)]


def receptacle(iquad_type: str, index: int = 0):
    return [r for r in load_layout(SCENE).receptacles if r.iquad_type == iquad_type and r.capacity > 0][index]


def planner_only() -> PlannerOnlyAgent:
    return PlannerOnlyAgent(planner=FAST, perception=IdlessDetector(), navigation=NavigationConfig(mode="gt"))


def cabinets() -> set[str]:
    return {r.object_id for r in load_layout(SCENE).receptacles if r.iquad_type == "Cabinet"}


def test_a_detector_without_ids_completes_a_task_through_image_points():
    counter = receptacle("TableTop")
    sim = FakeKitchen(SCENE, contents={"Apple|1": counter.object_id}, start=counter.opening_pose)
    task = VSPEpisode(SCENE, 0, "Put an apple in a cabinet.", "Apple", "Cabinet")
    outcome = planner_only().run_episode(sim, None, task)
    assert outcome.status == "goal_reached", outcome.trace
    actions = [a.split()[0] for entry in outcome.trace for a in entry["actions"]]
    assert {"(pickupobject", "(openobject", "(putobject", "(closeobject"} <= set(actions)
    assert sim.where["Apple|1"] in cabinets() and not sim.opened
    assert all(r.record.instance_id is None for r in outcome.knowledge.receptacles())


def _episode_facing(cabinet, **kitchen):
    sim = FakeKitchen(SCENE, start=cabinet.opening_pose, **kitchen)
    task = VSPEpisode(SCENE, 0, "Put an apple in a cabinet.", "Apple", "Cabinet")
    agent = planner_only()
    run = agent._episode(sim, task, agent.perception, agent.navigation, receptacles_known=False)
    run.observer.look()
    low, high = np.array(cabinet.box_min), np.array(cabinet.box_max)
    record = max((r for r in run.knowledge.view.receptacles() if r.receptacle_class == "Cabinet"),
                 key=lambda r: Box3D(tuple(low), tuple(high)).intersection_volume(r.record.box.padded(0.05)))
    return sim, run, record.record_id


def test_a_door_found_already_open_is_believed_open_not_unreachable():
    # The agent cannot tell an open door from a closed one before it acts (a learned detector's
    # second record of a door it opened is the common case); the reply says which.
    cabinet = receptacle("Cabinet")
    sim, run, record_id = _episode_facing(cabinet, open_at_start=frozenset({cabinet.object_id}))
    assert not run.knowledge.view.receptacle(record_id).status.opened
    assert not run.planner._execute(OpenObject("agent0", "here", record_id), None)
    assert run.planner._failure == "already open"
    status = run.knowledge.view.receptacle(record_id).status
    assert status.opened and status.checked and not status.unreachable
    # And a close of a door already closed: believed closed, still reachable.
    sim.opened.clear()
    assert not run.planner._execute(CloseObject("agent0", "here", record_id), None)
    status = run.knowledge.view.receptacle(record_id).status
    assert run.planner._failure == "already closed" and not status.opened and not status.unreachable


def _knowledge_with(cells: np.ndarray, frame: GridFrame, box: Box3D):
    knowledge = KnowledgeState(frame)
    knowledge.claim_space().set_cells(cells)
    record_id = knowledge.claim_detections().add_receptacle("Cabinet", box, 1.0, None, True, None)
    return knowledge.view, record_id


def test_an_interaction_pose_on_the_map_keeps_clear_of_mapped_obstacles():
    frame = GridFrame(origin=(0, 0), shape=(10, 10))
    cells = np.full(frame.shape, FREE, dtype=np.int8)
    cells[:, 8:] = OCCUPIED  # a counter along one side, the cabinet in it
    box = Box3D((1.0, 0.0, 2.0), (1.5, 0.9, 2.25))  # cells (4..6, 8..9)
    view, record_id = _knowledge_with(cells, frame, box)
    pose = interaction_pose_near(view, view.receptacle(record_id))
    a, b = frame.index(pose.cell)
    # Not the floor at the counter's foot (b = 7, beside occupied cells), the next row out.
    assert b == 6 and 4 <= a <= 6
    assert pose.rotation == 0  # facing +z, the cabinet
    # With no cell clear of obstacles in reach, the nearest free one is still a pose.
    cells[:, :7] = OCCUPIED
    view, record_id = _knowledge_with(cells, frame, box)
    assert frame.index(interaction_pose_near(view, view.receptacle(record_id)).cell)[1] == 7


def test_a_planning_states_map_cells_place_each_receptacle_as_its_own_map_reading_does():
    # planning_state reads the map once (MapCells) for all its receptacles: the same poses.
    frame = GridFrame(origin=(0, 0), shape=(10, 10))
    cells = np.full(frame.shape, FREE, dtype=np.int8)
    cells[:, 8:] = OCCUPIED
    cells[0, :] = OCCUPIED
    knowledge = KnowledgeState(frame)
    knowledge.claim_space().set_cells(cells)
    detections = knowledge.claim_detections()
    boxes = [Box3D((1.0, 0.0, 2.0), (1.5, 0.9, 2.25)), Box3D((0.0, 0.0, 1.0), (0.25, 0.9, 1.5))]
    ids = [detections.add_receptacle("Cabinet", box, 1.0, None, True, None) for box in boxes]
    view = knowledge.view
    map_cells = MapCells.of(view.space)
    for record_id in ids:
        pose = interaction_pose_near(view, view.receptacle(record_id), map_cells=map_cells)
        assert pose is not None and pose == interaction_pose_near(view, view.receptacle(record_id))


def test_an_interaction_pose_on_the_map_is_one_the_agent_can_walk_to():
    frame = GridFrame(origin=(0, 0), shape=(10, 10))
    cells = np.full(frame.shape, FREE, dtype=np.int8)
    cells[:, 8:] = OCCUPIED  # the counter, the cabinet in it
    cells[:, 4] = OCCUPIED  # a wall between the agent's side (b < 4) and the counter's foot
    box = Box3D((1.0, 0.0, 2.0), (1.5, 0.9, 2.25))
    view, record_id = _knowledge_with(cells, frame, box)
    reachable = np.zeros(frame.shape, dtype=bool)
    reachable[:, :4] = True
    # Without knowing where the agent can walk, the nearest clear cell: behind the wall.
    assert frame.index(interaction_pose_near(view, view.receptacle(record_id)).cell)[1] == 6
    pose = interaction_pose_near(view, view.receptacle(record_id), reachable)
    a, b = frame.index(pose.cell)
    assert reachable[a, b] and b == 3  # beside the wall, but the only walkable row within reach
    assert pose.rotation == 0


def _sees_centre(pose, box: Box3D) -> bool:
    cx, _, cz = box.centre
    bearing = math.degrees(math.atan2(cx - pose.x, cz - pose.z))
    return abs((bearing - pose.rotation + 180) % 360 - 180) < FIELD_OF_VIEW / 2


def test_an_interaction_pose_on_the_map_has_the_box_in_the_frame():
    # A small box off the grid's axes: the nearest cells see it about 45 degrees off every heading.
    frame = GridFrame(origin=(0, 0), shape=(12, 12))
    cells = np.full(frame.shape, FREE, dtype=np.int8)
    box = Box3D((1.55, 0.8, 1.55), (1.7, 0.95, 1.7))
    view, record_id = _knowledge_with(cells, frame, box)
    pose = interaction_pose_near(view, view.receptacle(record_id))
    assert _sees_centre(pose, box)
    # The cell diagonally below the box is as near, and sees it 45 degrees off both headings.
    assert not any(_sees_centre(AgentPose(x=1.25, z=1.25, rotation=r, horizon=30), box) for r in (0, 90))


def test_an_interaction_pose_on_the_map_is_never_a_cell_that_failed():
    frame = GridFrame(origin=(0, 0), shape=(10, 10))
    cells = np.full(frame.shape, FREE, dtype=np.int8)
    cells[:, 8:] = OCCUPIED
    box = Box3D((1.0, 0.0, 2.0), (1.5, 0.9, 2.25))
    view, record_id = _knowledge_with(cells, frame, box)
    first = interaction_pose_near(view, view.receptacle(record_id))
    second = interaction_pose_near(view, view.receptacle(record_id), excluded=[first.cell])
    assert second.cell != first.cell and frame.index(second.cell)[1] == 6  # the next clear cell in reach
    everywhere = [frame.cell((a, b)) for a in range(10) for b in range(10)]
    assert interaction_pose_near(view, view.receptacle(record_id), excluded=everywhere) is None


def _location_of(run, record_id):
    _, poses, receptacles_at = run.planner.planning_state()
    return next((poses[name] for name, records in receptacles_at.items() if record_id in records), None)


def test_a_location_chosen_on_the_map_is_retried_elsewhere_before_its_receptacle_is_unreachable():
    _sim, run, record_id = _episode_facing(receptacle("Cabinet"))
    assert run.knowledge.view.receptacle(record_id).record.interaction_pose is None  # chosen on the map
    tried = []
    for _ in range(MAP_POSE_ATTEMPTS - 1):
        location = _location_of(run, record_id)
        assert location is not None and location.cell not in tried
        tried.append(location.cell)
        run.planner._note_failed_location(record_id, location.cell)
        assert not run.knowledge.view.receptacle(record_id).status.unreachable
    run.planner._note_failed_location(record_id, _location_of(run, record_id).cell)
    assert run.knowledge.view.receptacle(record_id).status.unreachable
    assert _location_of(run, record_id) is None  # left out of the problem


def test_an_act_that_finds_nothing_in_view_is_tried_from_another_cell():
    # A learned detector misses what it missed from one cell, the same way every time it looks
    # from there; from another cell it may see the door. One miss must not give the door up.
    _sim, run, record_id = _episode_facing(receptacle("Cabinet"))
    here = run.planner.actor.pose
    run.planner.observer.point_at = lambda object_class, box: None  # the view shows nothing of it
    assert not run.planner._execute(OpenObject("agent0", "here", record_id), None)
    assert run.planner._failure == "nothing of it in view to act on"
    assert not run.knowledge.view.receptacle(record_id).status.unreachable
    assert _location_of(run, record_id).cell != here.cell


def test_a_failed_act_at_a_location_the_detector_gave_is_final():
    # GT perception's locations are the layout's: nothing to guess again, as before retries.
    counter = receptacle("TableTop")
    sim = FakeKitchen(SCENE, contents={"Apple|1": counter.object_id}, start=counter.opening_pose)
    task = VSPEpisode(SCENE, 0, "Put an apple in a cabinet.", "Apple", "Cabinet")
    agent = PlannerOnlyAgent(planner=FAST, perception=GroundTruthDetector(), navigation=NavigationConfig(mode="gt"))
    run = agent._episode(sim, task, agent.perception, agent.navigation, receptacles_known=False)
    run.observer.look()
    (apple,) = [o for o in run.knowledge.view.objects() if o.object_class == "Apple"]
    assert run.knowledge.view.receptacle(apple.container).record.interaction_pose is not None
    run.planner._note_failed_pickup(apple.record_id, apple.container)
    assert apple.record_id in run.knowledge.view.abandoned_objects
    assert not run.knowledge.view.receptacle(apple.container).status.unreachable
    run.planner._note_failed_location(apple.container, counter.opening_pose.cell)
    assert run.knowledge.view.receptacle(apple.container).status.unreachable


def test_a_door_is_closed_where_it_was_opened():
    # Opened, a door shows the agent something else (here the fake's open cabinet is a flat
    # floor), so a detection matched afresh may miss it or be a neighbour's; the point it was
    # opened at, from the same pose, is the door.
    cabinet = receptacle("Cabinet")
    sim, run, record_id = _episode_facing(cabinet)
    assert run.planner._execute(OpenObject("agent0", "here", record_id), None)
    opened = set(sim.opened)
    assert len(opened) == 1
    assert run.planner._execute(CloseObject("agent0", "here", record_id), None), run.planner._failure
    assert not sim.opened
    assert not run.knowledge.view.receptacle(record_id).status.opened


def test_a_door_opened_by_image_point_stays_where_it_was_opened_until_closed():
    # The map would place this cabinet's location elsewhere (interaction_pose_near); once the agent
    # has opened it from here, the plan must come back here to close it, where its point is known.
    cabinet = receptacle("Cabinet")
    _sim, run, record_id = _episode_facing(cabinet)
    assert interaction_pose_near(run.knowledge.view, run.knowledge.view.receptacle(record_id)) != cabinet.opening_pose

    def located_at():
        _, poses, receptacles_at = run.planner.planning_state()
        return [poses[name] for name, records in receptacles_at.items() if record_id in records]

    assert run.planner._execute(OpenObject("agent0", "here", record_id), None)
    assert located_at() == [cabinet.opening_pose]
    assert run.planner._execute(CloseObject("agent0", "here", record_id), None)
    assert located_at() == [interaction_pose_near(run.knowledge.view, run.knowledge.view.receptacle(record_id))]


def test_a_door_that_uncovers_another_at_its_point_is_closed_by_a_fresh_look():
    # Swung open, a door can show another, closed door at the point it was opened at. The
    # "already closed" reply is then about that other door: this one is named afresh from the
    # view and closed, not believed closed and left open (which fails a VSP task at its end).
    sim, run, record_id = _episode_facing(receptacle("Cabinet"))
    assert run.planner._execute(OpenObject("agent0", "here", record_id), None)
    (door,) = sim.opened
    other = next(c for c in sorted(cabinets() - {door}) if sim._reachable(c) == "")
    stored = run.planner._opened_at[record_id][1]
    shows = sim._object_at
    sim._object_at = lambda at: other if at == stored else shows(at)
    # The view's detection of this door (the fake draws an open door flat, so that the
    # detection the Observer matches would be a neighbour's; take the door's own pixels).
    observation = sim.observe(("segmentation",))
    rows, cols = np.nonzero(observation.segmentation == observation.instance_ids.index(door))
    door_point = ((cols[0] + 0.5) / observation.segmentation.shape[1], (rows[0] + 0.5) / observation.segmentation.shape[0])
    run.planner._target = lambda record, record_class: {"point": door_point}
    assert run.planner._execute(CloseObject("agent0", "here", record_id), None), run.planner._failure
    assert not sim.opened and door_point != stored
    assert not run.knowledge.view.receptacle(record_id).status.opened


def test_a_pickup_that_fails_is_tried_from_another_cell_before_the_object_is_given_up():
    counter = receptacle("TableTop")
    sim = FakeKitchen(SCENE, contents={"Apple|1": counter.object_id}, start=counter.opening_pose)
    task = VSPEpisode(SCENE, 0, "Put an apple in a cabinet.", "Apple", "Cabinet")
    agent = planner_only()
    run = agent._episode(sim, task, agent.perception, agent.navigation, receptacles_known=False)
    run.observer.look()
    (apple,) = [o for o in run.knowledge.view.objects() if o.object_class == "Apple"]
    counter_id = apple.container
    run.planner.observer.point_at = lambda object_class, box: None  # the view shows nothing of it
    pickup = PickupObject("agent0", "here", apple.record_id, counter_id)
    for attempt in range(MAP_POSE_ATTEMPTS):
        location = _location_of(run, counter_id)
        assert run.planner.navigator.go_to(location).arrived
        assert apple.record_id not in run.knowledge.view.abandoned_objects
        assert not run.planner._execute(pickup, None)
        assert run.planner._failure == "nothing of it in view to act on"
        if attempt < MAP_POSE_ATTEMPTS - 1:
            assert _location_of(run, counter_id).cell != location.cell  # the counter's location moved
    assert apple.record_id in run.knowledge.view.abandoned_objects
    assert run.knowledge.view.receptacle(counter_id).status.unreachable
