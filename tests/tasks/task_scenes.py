"""Hand-made SceneMetadata for answer and success tests."""

from hiprl.sim.types import AgentPose, ObjectState, SceneMetadata


def obj(object_id: str, iquad_type: str, parent: str | None = None, *, receptacle: bool = False,
        openable: bool = False, is_open: bool = False, object_type: str | None = None) -> ObjectState:
    return ObjectState(
        object_id=object_id, object_type=object_type or iquad_type, iquad_type=iquad_type,
        position=(0.0, 0.0, 0.0), box_min=(0.0, 0.0, 0.0), box_max=(0.1, 0.1, 0.1),
        is_receptacle=receptacle, openable=openable, is_open=is_open, pickupable=not receptacle,
        parent=parent, contents=(), visible=False, distance=1.0,
    )


def scene(*objects: ObjectState, held: str | None = None) -> SceneMetadata:
    return SceneMetadata("FloorPlan1", AgentPose(0.0, 0.0, 0, 0), held, tuple(objects))


def kitchen(*small: ObjectState, held: str | None = None, fridge_open: bool = False) -> SceneMetadata:
    """A fridge, a drawer (a Cabinet to IQUAD), a sink, a counter top and the given small objects."""
    return scene(
        obj("Fridge|1", "Fridge", receptacle=True, openable=True, is_open=fridge_open),
        obj("Drawer|1", "Cabinet", receptacle=True, openable=True, object_type="Drawer"),
        obj("Sink|1", "Sink", receptacle=True),
        obj("CounterTop|1", "TableTop", receptacle=True, object_type="CounterTop"),
        *small,
        held=held,
    )
