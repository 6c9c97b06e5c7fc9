"""What HIP-RL's hierarchical environment and Learning Only's primitive one share:
an episode of a kitchen (IQA, VSP) or a house (EQA) wired to the knowledge state
and the direct controllers, the network's view of it (shaped by the task's
interface, hiprl.learning.task_interface), how an episode is judged, and the
factory that builds environments in training workers and deals out episodes.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from PIL import Image

from hiprl.controllers.agents import EpisodeControllers
from hiprl.controllers.answerer import answer as rule_based_answer
from hiprl.controllers.navigator import NavigationConfig
from hiprl.errors import ConfigError
from hiprl.knowledge import FREE, Box3D, object_map
from hiprl.learning.environment import EpisodeJudgement, MetaObservation, RewardConfig
from hiprl.learning.task_interface import EXTRA_CHANNELS, TaskInterface, task_interface
from hiprl.perception import Detection, Detector
from hiprl.perception.geometry import Intrinsics, project
from hiprl.planning import DOMAIN_PATH, Planner, load_domain
from hiprl.sim.interface import Simulator
from hiprl.sim.kept import KeptSimulators
from hiprl.sim.types import AgentPose

#: The kitchens' object map channels (IQA and VSP); EQA's: task_interface("eqa").map_channels.
MAP_CHANNELS = task_interface("iqa").map_channels


def subject_mask(detections: list[Detection], subject_class: str, pose: AgentPose, intrinsics: Intrinsics,
                 camera_shape: tuple[int, int], size: int) -> np.ndarray:
    """(size, size) uint8, 255 inside the image rectangle of each detection of `subject_class`:
    its 3D box's corners in front of the camera projected into the view (a camera of
    `camera_shape` rows x columns, scaled to `size`), the box-filled mask the paper's
    authors fed their IQA Stopper. A detector's own output only: no simulator masks."""
    mask = np.zeros((size, size), dtype=np.uint8)
    rows_scale, cols_scale = size / camera_shape[0], size / camera_shape[1]
    for detection in detections:
        if detection.object_class != subject_class:
            continue
        rows, cols, depth = project(_corners(detection.box), pose, intrinsics)
        front = depth > 1e-3
        if not front.any():
            continue
        top, bottom = int(np.floor(rows[front].min() * rows_scale)), int(np.ceil(rows[front].max() * rows_scale))
        left, right = int(np.floor(cols[front].min() * cols_scale)), int(np.ceil(cols[front].max() * cols_scale))
        mask[max(top, 0):min(bottom + 1, size), max(left, 0):min(right + 1, size)] = 255
    return mask


def _corners(box: Box3D) -> np.ndarray:
    """(8, 3): every combination of the box's low and high x, y and z."""
    return np.array(list(itertools.product(*zip(box.min, box.max))), dtype=float)


@dataclass(frozen=True)
class EpisodeConfig:
    """Settings both environments share."""

    max_steps: int = 1000  # primitive actions per episode
    image_size: int = 64
    rewards: RewardConfig = field(default_factory=RewardConfig)
    merge_iou: float = 0.3  # the detector's 3D IoU for merging detections
    merge_overlap: float | None = 0.5  # without ids, also merge when this share of the smaller box overlaps
    min_views: int = 1  # without ids, a detection becomes a record once this many views have seen it
    planner_timeout: float = 10.0
    replan_every_step: bool = False
    search_unseen: bool = True  # VSP: the Planner looks in closed receptacles while the object is unseen

    def __post_init__(self) -> None:
        for name in ("max_steps", "image_size", "min_views"):
            if getattr(self, name) < 1:
                raise ConfigError(f"{name}={getattr(self, name)}: must be at least 1")


class KitchenEpisodeEnv:
    """The part of an environment that runs an episode and shows it to the network.

    `simulator_for(scene)` gives a room's (or house's) simulator (training keeps one per
    scene; evaluation hands in the runner's). Episodes are the tasks package's IQA, VSP or
    EQA episodes, of `task`, whose interface fixes the map's classes, the answers and the
    image's channels.
    """

    def __init__(self, simulator_for: Callable[[str], Simulator], detector: Detector, navigation: NavigationConfig,
                 planner: Planner, config: EpisodeConfig, task: str = "iqa") -> None:
        self.simulator_for, self.detector, self.navigation, self.planner = simulator_for, detector, navigation, planner
        self.config = config
        self.interface: TaskInterface = task_interface(task)
        self.map_channels = self.interface.map_channels
        self.image_channels = self.interface.image_channels
        self.domain_text = load_domain(DOMAIN_PATH)
        self.run: EpisodeControllers | None = None

    def start(self, episode: Any) -> None:
        """A fresh episode: simulator reset to its seed, empty knowledge, the first view detected."""
        self.episode = episode
        self.sim = self.simulator_for(episode.scene)
        c = self.config
        self.run = EpisodeControllers(self.sim, episode, detector=self.detector, navigation=self.navigation,
                            planner=self.planner, domain_text=self.domain_text, max_steps=c.max_steps,
                            planner_timeout=c.planner_timeout, merge_iou=c.merge_iou,
                            merge_overlap=c.merge_overlap, min_views=c.min_views,
                            replan_every_step=c.replan_every_step, receptacles_known=False,
                            search_unseen=c.search_unseen)
        self.run.observer.look()  # the detector sees the first view, as Planner Only's does

    @property
    def has_question(self) -> bool:
        return hasattr(self.episode, "question")

    @property
    def text(self) -> str:
        return self.episode.question if self.has_question else self.episode.task

    def observation(self) -> MetaObservation:
        """The network's inputs now; the Answerer's reading, read once, feeds the features and
        (EQA) the answer head's skip."""
        reading = self.answerer_reading()
        features = self._features(reading)
        return MetaObservation(self.object_map(), self.text, self.image(), features,
                               reading if self.interface.reading_skip else None)

    def _features(self, reading: np.ndarray) -> np.ndarray:
        """The environment's feature vector, the Answerer's `reading` among them."""
        raise NotImplementedError

    def object_map(self) -> np.ndarray:
        view = self.run.knowledge.view
        space = view.space
        extra = np.zeros((len(EXTRA_CHANNELS),) + space.frame.shape, dtype=np.float32)
        extra[0] = space.cells == FREE
        extra[1] = space.seen
        for pose in space.visited:
            if space.frame.contains(pose.cell):
                extra[2][space.frame.index(pose.cell)] = 1.0
        here = self.run.actor.pose.cell
        if space.frame.contains(here):
            extra[3][space.frame.index(here)] = 1.0
        return np.concatenate([object_map(view, self.interface.map_classes), extra])

    def image(self) -> np.ndarray:
        """The current view at the network's size: RGB, and EQA's subject mask as a fourth channel."""
        rgb = self.run.actor.view(("rgb",)).rgb  # the last look's, when it rendered RGB
        camera_shape = rgb.shape[:2]
        size = self.config.image_size
        if rgb.shape[:2] != (size, size):
            rgb = np.array(Image.fromarray(rgb).resize((size, size), Image.BILINEAR))
        if not self.interface.subject_mask:
            return rgb
        # The last look's detections, if nothing was done since (controllers end on a look).
        detections = self.run.observer.detections_in_view() or []
        mask = subject_mask(detections, self.run.goal.object_class, self.run.actor.pose,
                            self.run.navigator.intrinsics, camera_shape, size)
        return np.concatenate([rgb, mask[:, :, None]], axis=2)

    def answerer_reading(self) -> np.ndarray:
        """One-hot of the rule-based Answerer's answer from the knowledge state (zeros for VSP):
        the detector's tally that the paper hands its Stopper."""
        reading = np.zeros(len(self.interface.answers), dtype=np.float32)
        answered = rule_based_answer(self.run.knowledge.view, self.run.goal)
        if answered is not None:
            reading[self.interface.answer_index(answered)] = 1.0
        return reading

    def judge(self, answer: int | None, learner_steps: int, ended_by: str) -> EpisodeJudgement:
        """IQA, EQA: the answer given is the true one; VSP: the task's goal holds in the true scene."""
        common = {"primitive_steps": self.run.actor.steps, "learner_steps": learner_steps, "ended_by": ended_by,
                  "details": {"trace": list(self.run.trace)}}
        if self.has_question:
            answers = self.interface.answers
            truth = self.interface.answer_index(self.episode.answer)
            return EpisodeJudgement(success=answer == truth, answer=answers[answer] if answer is not None else None,
                                    true_answer=truth, **common)
        from hiprl.tasks.vsp import vsp_success

        return EpisodeJudgement(success=vsp_success(self.episode, self.sim.metadata()), **common)

    def final_reward(self, outcome: EpisodeJudgement) -> float:
        rewards = self.config.rewards
        return rewards.success if outcome.success else rewards.failure


@dataclass(frozen=True)
class KitchenFactory:
    """Builds kitchen environments in training workers and deals out training episodes.

    Everything here pickles (workers are separate processes): `make_env(simulator_for)`
    builds one environment around a room-to-simulator function, `make_simulator(scene)`
    a room's simulator, `episodes(count, seed)` the training episodes (deterministic).
    Worker w's i-th episode is entry (i * workers + w) mod `episode_count`.
    """

    make_env_around: Callable[[Callable[[str], Simulator]], Any]
    make_simulator: Callable[[str], Simulator]
    episodes: Callable[[int, int], list]
    workers: int
    episode_count: int = 2000
    seed: int = 0

    def make_env(self, worker: int) -> Any:
        return self.make_env_around(KeptSimulators(self.make_simulator))

    def episode(self, worker: int, index: int) -> Any:
        pool = _episode_pool(self.episodes, self.episode_count, self.seed)
        return pool[(index * self.workers + worker) % len(pool)]


_POOLS: dict[tuple, list] = {}


def _episode_pool(episodes: Callable[[int, int], list], count: int, seed: int) -> list:
    key = (episodes, count, seed)
    if key not in _POOLS:
        _POOLS[key] = list(episodes(count, seed))
    return _POOLS[key]
