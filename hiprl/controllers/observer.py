"""Running the Object Detector on the current view: the paper runs it after
navigation finishes and at the Scanner's stops, not at every step."""

from __future__ import annotations

from hiprl.controllers.acting import Actor
from hiprl.controllers.navigator import Navigator
from hiprl.perception import DetectionFusion, Detector, FusionResult


class Observer:
    """Renders what the detector needs, detects, and hands the view to the
    detections section (through its fusion) and to the Navigator's map."""

    def __init__(self, actor: Actor, detector: Detector, fusion: DetectionFusion, navigator: Navigator):
        self.actor = actor
        self.detector = detector
        self.fusion = fusion
        self.navigator = navigator
        self.modalities = tuple(dict.fromkeys(tuple(detector.modalities) + ("depth",)))
        self.calls = 0

    def look(self) -> FusionResult:
        observation = self.actor.observe(self.modalities)
        self.calls += 1
        with self.actor.timed("detection"):
            result = self.fusion.integrate(self.detector.detect(observation, self.navigator.intrinsics))
        with self.actor.timed("mapping"):
            self.navigator.observe(observation)
        return result
