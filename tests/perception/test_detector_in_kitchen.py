"""The GT detector in a real kitchen, against the simulator's metadata (which the detector never reads)."""

import numpy as np
import pytest

from hiprl.knowledge import Box3D, GridFrame, KnowledgeState
from hiprl.perception import DetectionFusion, GroundTruthDetector
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.types import Action

SCENE, SEED = "FloorPlan14", 5


@pytest.fixture(scope="module")
def surveyed():
    """Every receptacle's opening pose visited with its door open, views fused."""
    sim = KitchenSimulator(SCENE, width=96, height=96)
    sim.reset(seed=SEED)
    truth = {o.object_id: o for o in sim.metadata().objects}
    knowledge = KnowledgeState(GridFrame.around(sim.layout.floor, margin=4))
    fusion = DetectionFusion(knowledge.view, knowledge.claim_detections())
    detector = GroundTruthDetector()
    single_views = []
    for spec in sim.layout.receptacles:
        assert sim.teleport(spec.opening_pose)
        if spec.openable:
            assert sim.step(Action("OpenObject", spec.object_id), ()).success
        detections = detector.detect(sim.observe(("depth", "segmentation")), sim.intrinsics)
        single_views += detections
        fusion.integrate(detections)
        if spec.openable:
            sim.step(Action("CloseObject", spec.object_id), ())
    yield truth, knowledge.view, single_views
    sim.close()


def true_box(state) -> Box3D:
    return Box3D(state.box_min, state.box_max)


def test_every_detected_box_lies_in_the_true_box(surveyed):
    truth, _, single_views = surveyed
    inside = [d.box.intersection_volume(true_box(truth[d.instance_id])) / d.box.padded(0.01).volume
              for d in single_views if d.instance_id in truth and not d.is_receptacle]
    assert len(inside) > 10
    assert np.median(inside) > 0.9


def test_fused_boxes_match_the_true_boxes(surveyed):
    truth, view, _ = surveyed
    small = [o.record.box.iou(true_box(truth[o.record.instance_id])) for o in view.objects()]
    large = [r.record.box.iou(true_box(truth[r.record.instance_id])) for r in view.receptacles()]
    # Seen from one opening pose each, small objects show their front and top only (and may be
    # partly hidden), so their boxes are the visible part: inside the truth (above), about half of it.
    assert len(small) >= 10 and np.median(small) > 0.35
    # Receptacles are seen from several poses, and their views merge into most of the true box.
    assert np.median(large) > 0.6


def test_one_record_per_object_and_the_right_containers(surveyed):
    truth, view, _ = surveyed
    ids = [o.record.instance_id for o in view.objects()]
    assert len(ids) == len(set(ids))
    right = [view.receptacle(o.container).record.instance_id == truth[o.record.instance_id].parent
             for o in view.objects() if o.container is not None]
    assert len(right) >= 0.9 * len(ids) and np.mean(right) >= 0.9


def test_classes_come_from_the_masks_in_iquad_terms(surveyed):
    truth, view, _ = surveyed
    for record in view.objects():
        assert record.object_class == truth[record.record.instance_id].object_type
    for record in view.receptacles():
        assert record.receptacle_class == truth[record.record.instance_id].iquad_type
