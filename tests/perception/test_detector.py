import numpy as np
import pytest
from synthetic_views import INTRINSICS, intrinsics, render

from hiprl.knowledge import Box3D, GridFrame, KnowledgeState
from hiprl.perception import (
    DetectionFusion,
    GroundTruthDetector,
    backproject,
    iquad_class_of_instance,
    project,
)
from hiprl.sim.types import AgentPose

COUNTER = ("CounterTop|+00.00|+00.90|+02.00", (-1.0, 0.0, 1.7), (1.0, 0.9, 2.3))
MUG = ("Mug|1", (0.1, 0.9, 1.9), (0.2, 1.0, 2.0))
POSE = AgentPose(0.0, 0.0, rotation=0, horizon=30)


def scene(*items):
    return {name: (low, high) for name, low, high in items}


def test_backproject_inverts_project():
    points = np.array([[0.3, 0.5, 2.0], [-0.7, 1.2, 1.1], [0.0, 0.0, 3.0]])
    pose = AgentPose(0.25, -0.5, rotation=90, horizon=30)
    rows, cols, depth = project(points, pose, INTRINSICS)
    np.testing.assert_allclose(backproject(rows, cols, depth, pose, INTRINSICS), points, atol=1e-9)


def test_class_comes_from_the_id_and_receptacles_map_to_iquad():
    assert iquad_class_of_instance("Mug|1") == "Mug"
    assert iquad_class_of_instance("Drawer|+00.95|+00.22|-02.20") == "Cabinet"
    assert iquad_class_of_instance("CounterTop|+00.69|+00.95|-02.48") == "TableTop"
    assert iquad_class_of_instance("StoveKnob|1") is None


def test_gt_boxes_match_the_true_boxes():
    observation = render(scene(COUNTER, MUG), POSE, size=256)
    detections = {d.instance_id: d for d in GroundTruthDetector().detect(observation, intrinsics(256))}
    assert set(detections) == {COUNTER[0], MUG[0]}
    mug = detections[MUG[0]]
    assert mug.object_class == "Mug" and not mug.is_receptacle
    # Seen from above and in front: the visible faces span the whole mug, up to a pixel's footprint.
    np.testing.assert_allclose(mug.box.min, MUG[1], atol=0.03)
    np.testing.assert_allclose(mug.box.max, MUG[2], atol=0.04)
    assert mug.box.iou(Box3D(MUG[1], MUG[2])) > 0.6
    counter = detections[COUNTER[0]]
    assert counter.object_class == "TableTop"
    visible = Box3D(COUNTER[1], COUNTER[2])
    assert counter.box.intersection_volume(visible) / counter.box.volume > 0.95


def test_the_held_object_is_not_a_detection():
    observation = render(scene(COUNTER, MUG), POSE)
    observation.held_object = MUG[0]
    assert [d.instance_id for d in GroundTruthDetector().detect(observation, INTRINSICS)] == [COUNTER[0]]


def test_missing_modalities_are_a_clear_error():
    observation = render(scene(MUG), POSE)
    observation.depth = None
    with pytest.raises(ValueError, match="segmentation and depth"):
        GroundTruthDetector().detect(observation, INTRINSICS)


@pytest.fixture
def knowledge():
    return KnowledgeState(GridFrame.around(np.array([[-1.0, 0.0], [1.0, 2.5]])))


def anonymous(detections):
    """The same detections as a learned detector would give them: no instance ids."""
    from dataclasses import replace
    return [replace(d, instance_id=None) for d in detections]


def test_fusion_merges_two_views_of_one_object_by_iou(knowledge):
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections(), merge_iou=0.3)
    detector = GroundTruthDetector()
    for pose in (POSE, AgentPose(0.25, 0.0, rotation=0, horizon=30), AgentPose(-0.25, 0.25, rotation=0, horizon=30)):
        fusion.integrate(anonymous(detector.detect(render(scene(COUNTER, MUG), pose, size=128), intrinsics(128))))
    assert len(knowledge.view.objects()) == 1
    assert len(knowledge.view.receptacles()) == 1
    mug = knowledge.view.objects()[0]
    assert mug.record.box.iou(Box3D(MUG[1], MUG[2])) > 0.4
    assert mug.container == knowledge.view.receptacles()[0].record_id  # resting on the counter


def test_fusion_keeps_separate_objects_apart(knowledge):
    other = ("Mug|2", (-0.4, 0.9, 1.9), (-0.3, 1.0, 2.0))
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections(), merge_iou=0.3)
    detections = GroundTruthDetector().detect(render(scene(COUNTER, MUG, other), POSE), INTRINSICS)
    fusion.integrate(anonymous(detections))
    fusion.integrate(anonymous(detections))
    assert len(knowledge.view.objects()) == 2


def test_fusion_threshold_is_configurable(knowledge):
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections(), merge_iou=0.3)
    box = Box3D((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    shifted = Box3D((0.5, 0.0, 0.0), (1.5, 1.0, 1.0))  # IoU 1/3
    from hiprl.perception import Detection
    fusion.integrate([Detection("Mug", box, 1.0, 10)])
    fusion.integrate([Detection("Mug", shifted, 1.0, 10)])
    assert len(knowledge.view.objects()) == 1
    fusion.merge_iou = 0.5
    fusion.integrate([Detection("Mug", Box3D((2.0, 0.0, 0.0), (3.0, 1.0, 1.0)), 1.0, 10)])
    fusion.integrate([Detection("Mug", Box3D((2.5, 0.0, 0.0), (3.5, 1.0, 1.0)), 1.0, 10)])
    assert len(knowledge.view.objects()) == 3


def test_an_object_inside_a_cabinet_gets_the_cabinet(knowledge):
    cabinet = ("Cabinet|+00.00|+00.40|+02.00", (-0.3, 0.0, 1.8), (0.3, 0.8, 2.3))
    cup = ("Bowl|1", (-0.1, 0.1, 2.0), (0.1, 0.2, 2.2))
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections())
    from hiprl.perception import Detection
    fusion.integrate([Detection("Cabinet", Box3D(cabinet[1], cabinet[2]), 1.0, 100, cabinet[0]),
                      Detection("TableTop", Box3D((-1.0, 0.8, 1.7), (1.0, 0.9, 2.3)), 1.0, 100, COUNTER[0]),
                      Detection("Bowl", Box3D(cup[1], cup[2]), 1.0, 10, cup[0])])
    bowl = knowledge.view.objects()[0]
    assert knowledge.view.receptacle(bowl.container).receptacle_class == "Cabinet"


def test_a_detection_points_at_its_own_pixels():
    """The image point an interaction names (x, y in [0, 1]) falls on the detected instance."""
    observation = render(scene(COUNTER, MUG), POSE, size=128)
    detections = GroundTruthDetector().detect(observation, intrinsics(128))
    assert {d.instance_id for d in detections} == {COUNTER[0], MUG[0]}
    for detection in detections:
        x, y = detection.point
        assert 0.0 <= x <= 1.0 and 0.0 <= y <= 1.0
        label = observation.segmentation[int(y * 128), int(x * 128)]
        assert observation.instance_ids[label] == detection.instance_id


def test_without_ids_a_partial_view_inside_a_known_box_joins_it(knowledge):
    """A view of one end of a counter has a small IoU with the counter's fused box (the paper's
    rule makes a second record); with merge_overlap it joins the record it lies in."""
    from hiprl.perception import Detection
    counter = Box3D((-1.0, 0.8, 1.7), (1.0, 0.9, 2.3))
    one_end = Box3D((-1.0, 0.8, 1.7), (-0.6, 0.9, 2.3))  # a fifth of it: IoU 0.2
    paper = DetectionFusion(knowledge.view, knowledge.claim_detections(), merge_iou=0.3)
    paper.integrate([Detection("TableTop", counter, 1.0, 100)])
    paper.integrate([Detection("TableTop", one_end, 1.0, 20)])
    assert len(knowledge.view.receptacles()) == 2
    fresh = KnowledgeState(GridFrame.around(np.array([[-1.0, 0.0], [1.0, 2.5]])))
    overlap = DetectionFusion(fresh.view, fresh.claim_detections(), merge_iou=0.3, merge_overlap=0.5)
    overlap.integrate([Detection("TableTop", counter, 1.0, 100)])
    overlap.integrate([Detection("TableTop", one_end, 1.0, 20)])
    overlap.integrate([Detection("Cabinet", one_end, 1.0, 20)])  # another class never joins
    assert [k.receptacle_class for k in fresh.view.receptacles()] == ["TableTop", "Cabinet"]
    other = KnowledgeState(GridFrame.around(np.array([[-1.0, 0.0], [1.0, 2.5]])))
    with pytest.raises(ValueError, match="merge_overlap"):
        DetectionFusion(other.view, other.claim_detections(), merge_overlap=0.0)


def _fresh_knowledge() -> KnowledgeState:
    return KnowledgeState(GridFrame.around(np.array([[-1.0, 0.0], [1.0, 2.5]])))


def test_without_ids_a_detection_becomes_a_record_once_enough_views_have_seen_it():
    """With min_views=2 a detection seen in one view only (a false positive, most often) is
    never written; one seen again in a later view is, with the box both sightings span. Two
    detections in one view count as one sighting, and a detection with an id is written at once."""
    from hiprl.perception import Detection
    knowledge = _fresh_knowledge()
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections(), merge_overlap=0.5, min_views=2)
    cabinet = Box3D((0.0, 0.0, 2.0), (0.5, 0.8, 2.4))
    grown = Box3D((0.0, 0.0, 2.0), (0.6, 0.8, 2.4))
    stray = Box3D((-1.0, 0.0, 1.0), (-0.8, 0.3, 1.2))
    first = fusion.integrate([Detection("Cabinet", cabinet, 0.6, 50), Detection("Cabinet", cabinet, 0.5, 40),
                              Detection("Fridge", stray, 0.4, 10)])
    assert first.new_receptacles == () and len(knowledge.view.receptacles()) == 0
    second = fusion.integrate([Detection("Cabinet", grown, 0.9, 60), Detection("Bowl", stray, 1.0, 8, "Bowl|1")])
    (record,) = [k.record for k in knowledge.view.receptacles()]
    assert second.new_receptacles == (record.record_id,)
    assert (record.receptacle_class, record.box, record.score) == ("Cabinet", grown, 0.9)
    assert [k.object_class for k in knowledge.view.objects()] == ["Bowl"]  # an id needs no second view
    fusion.integrate([Detection("Cabinet", cabinet, 0.7, 50)])  # joins the record, as any later sighting
    assert len(knowledge.view.receptacles()) == 1
    other = _fresh_knowledge()
    with pytest.raises(ValueError, match="min_views"):
        DetectionFusion(other.view, other.claim_detections(), min_views=0)


def test_a_receptacle_record_keeps_the_pose_it_was_first_recorded_from():
    from hiprl.perception import Detection
    knowledge = _fresh_knowledge()
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections())
    cabinet = Box3D((0.0, 0.0, 2.0), (0.5, 0.8, 2.4))
    first, later = AgentPose(0.0, 0.5, rotation=0, horizon=0), AgentPose(0.25, 1.0, rotation=0, horizon=30)
    fusion.integrate([Detection("Cabinet", cabinet, 0.6, 50)], seen_from=first)
    fusion.integrate([Detection("Cabinet", cabinet, 0.9, 80)], seen_from=later)  # the same cabinet again
    (record,) = [k.record for k in knowledge.view.receptacles()]
    assert record.seen_from == first
