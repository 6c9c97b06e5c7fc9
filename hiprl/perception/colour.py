"""Naming an object's colour from its pixels, for EQA's "what color is the sofa?".

The agent answers from what it sees: the pixels of the object's mask in its RGB image. Rendering
scales a material's colour by its lighting (the headlight and the sun, per face), so a white
sofa's shaded side can be darker than a grey one's lit top: a namer is fitted to rendered views.

- Feature (`colour_feature`): the per-channel median and 95th percentile of the pixels, in
  [0, 1]. Shading darkens whole faces, so the median is the colour of the object's typical face
  and the 95th percentile that of its best-lit one, which keeps white apart from grey and grey
  from black; both are order statistics, so the shade and accent parts (seams, handles,
  screens) that cover a minority of the mask move them little. Where accents cover most of it
  (a plant's leaves over its pot, a grey bed's white mattress, a dressing table's mirror) the
  feature describes them instead: most of the namer's misses.
- Model (`ColourNamer`): one Gaussian per colour name over the feature (quadratic discriminant
  analysis, equal priors): a feature is named by the Gaussian under which it is likeliest. A
  nearest centroid or one shared covariance cannot follow how each colour spreads along its own
  shading direction (88% and 92% of unseen views against 98.6%; benchmarks/perception/colour.md).
- Fitting data (`house_views`): each object of a training house seen from VIEWS_PER_OBJECT of
  its viewing poses (seeded by the house, the object and a seed), the views where it covers at
  least MIN_PIXELS, labelled with its true colour. The shipped table was made by

      python -m hiprl.perception.colour fit --houses 200 --out hiprl/perception/weights/colour_namer.json
"""

from __future__ import annotations

import argparse
import functools
import json
import zlib
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hiprl.sim.house_layout import COLOURS, HouseObject, house_name, load_house, viewing_poses
from hiprl.sim.types import Observation

PERCENTILES = (50, 95)  # per channel, in this order: the feature is (R50, G50, B50, R95, G95, B95)
FEATURE_SIZE = 3 * len(PERCENTILES)
#: added to each colour's covariance, (2.5 grey levels) squared: a little over the images'
#: quantisation, so that a colour whose views barely vary (a deep red's green channel) still
#: has an invertible one
RIDGE = 1e-4
MIN_PIXELS = 10  # at 64x64; fewer pixels are mostly edge, mixed with what lies behind
VIEWS_PER_OBJECT = 4
IMAGE_SIZE = 64
SHIPPED_TABLE = Path(__file__).parent / "weights" / "colour_namer.json"


def colour_feature(pixels: np.ndarray) -> tuple[float, ...]:
    """The colour feature of an object's pixels, an (N, 3) array of RGB values (uint8): per
    channel its median and 95th percentile (nearest rank), scaled to [0, 1]."""
    pixels = np.asarray(pixels)
    if pixels.ndim != 2 or pixels.shape[1] != 3:
        raise ValueError(f"colour_feature wants an (N, 3) array of RGB pixels, got shape {pixels.shape}")
    if pixels.dtype != np.uint8:  # an image scaled to [0, 1] would be named as black
        raise ValueError(f"colour_feature wants uint8 RGB pixels (0 to 255), got {pixels.dtype}")
    if len(pixels) == 0:
        raise ValueError("colour_feature needs at least one pixel, got none")
    ranks = [round(q / 100 * (len(pixels) - 1)) for q in PERCENTILES]
    # A partial sort finds the order statistics in linear time: this runs for every detection.
    return tuple((np.partition(pixels, ranks, axis=0)[ranks].ravel() / 255).tolist())


def colour_pixels(rgb: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The (N, 3) pixels of an (H, W, 3) image to read a predicted (H, W) mask's colour from: its
    interior (the pixels whose four neighbours are in the mask too) when that holds MIN_PIXELS,
    else all of it. A network's mask bleeds a pixel into what lies around the object (floor,
    wall), which moves the feature's 95th percentile most: on objects of the unseen houses
    seen from their viewing poses, the shipped namer names 96.0% of the learned masks' interiors
    right and 92.5% of the whole masks (98.7% of the true masks;
    benchmarks/perception/colour_learned.md)."""
    padded = np.pad(mask, 1)
    core = mask & padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    return rgb[core] if int(core.sum()) >= MIN_PIXELS else rgb[mask]


@dataclass(frozen=True, eq=False)
class ColourNamer:
    """A Gaussian per colour name over `colour_feature`s; `name` gives the likeliest."""

    colours: tuple[str, ...]
    means: np.ndarray  # (colours, FEATURE_SIZE)
    covariances: np.ndarray  # (colours, FEATURE_SIZE, FEATURE_SIZE)

    def __post_init__(self):
        unknown = set(self.colours) - set(COLOURS)
        if unknown:
            raise ValueError(f"not EQA colour names: {sorted(unknown)}")
        expected = (len(self.colours), FEATURE_SIZE)
        if self.means.shape != expected or self.covariances.shape != expected + (FEATURE_SIZE,):
            raise ValueError(f"a namer of {len(self.colours)} colours wants means of shape {expected} and "
                             f"covariances of shape {expected + (FEATURE_SIZE,)}, got {self.means.shape} "
                             f"and {self.covariances.shape}")

    @functools.cached_property
    def _precisions(self) -> np.ndarray:
        return np.linalg.inv(self.covariances)

    @functools.cached_property
    def _log_determinants(self) -> np.ndarray:
        return np.linalg.slogdet(self.covariances)[1]

    def name(self, feature: Sequence[float]) -> str:
        """The colour name (one of COLOURS) of a `colour_feature`."""
        return self.colours[int(np.argmin(self.costs(np.asarray(feature, dtype=float)[None])[0]))]

    def names(self, features: np.ndarray) -> list[str]:
        """The colour names of (N, FEATURE_SIZE) features."""
        return [self.colours[index] for index in self.costs(features).argmin(axis=1)]

    def costs(self, features: np.ndarray) -> np.ndarray:
        """(N, colours) minus twice each colour's log-likelihood of each of the (N, FEATURE_SIZE)
        features, up to a constant: the lowest names the feature."""
        offsets = np.asarray(features, dtype=float)[:, None, :] - self.means[None]
        return np.einsum("nkd,kde,nke->nk", offsets, self._precisions, offsets) + self._log_determinants

    def to_json(self) -> dict:
        return {"feature": {"percentiles": list(PERCENTILES)},
                "colours": {colour: {"mean": mean.tolist(), "covariance": covariance.tolist()}
                            for colour, mean, covariance in zip(self.colours, self.means, self.covariances)}}

    @classmethod
    def from_json(cls, table: dict) -> ColourNamer:
        percentiles = tuple(table["feature"]["percentiles"])
        if percentiles != PERCENTILES:
            raise ValueError(f"the table was fitted to percentiles {percentiles}, colour_feature computes "
                             f"{PERCENTILES}: refit it")
        colours = table["colours"]
        return cls(tuple(colours), np.array([c["mean"] for c in colours.values()], dtype=float),
                   np.array([c["covariance"] for c in colours.values()], dtype=float))

    @classmethod
    @functools.cache
    def load(cls) -> ColourNamer:
        """The shipped namer (SHIPPED_TABLE), read once."""
        return cls.from_json(json.loads(SHIPPED_TABLE.read_text()))


def fit(features: np.ndarray, names: Sequence[str]) -> ColourNamer:
    """The namer of (N, FEATURE_SIZE) features with their true colour names: each colour's mean
    and covariance (plus RIDGE). Every colour of COLOURS needs at least two features."""
    features, names = np.asarray(features, dtype=float), np.asarray(names)
    if features.shape != (len(names), FEATURE_SIZE):
        raise ValueError(f"fit wants ({len(names)}, {FEATURE_SIZE}) features for {len(names)} names, "
                         f"got {features.shape}")
    means, covariances = [], []
    for colour in COLOURS:
        own = features[names == colour]
        if len(own) < 2:
            raise ValueError(f"fit needs at least two features of each colour, got {len(own)} of {colour}")
        means.append(own.mean(axis=0))
        covariances.append(np.cov(own, rowvar=False) + RIDGE * np.eye(FEATURE_SIZE))
    return ColourNamer(COLOURS, np.array(means), np.array(covariances))


@dataclass(frozen=True)
class ColourView:
    """One object seen in one view: its feature, how many pixels made it, and its true colour."""

    scene: str
    object_id: str
    object_type: str
    colour: str
    feature: tuple[float, ...]
    pixels: int


def object_views(scene: str, views_per_object: int = VIEWS_PER_OBJECT, seed: int = 0,
                 size: int = IMAGE_SIZE) -> Iterator[tuple[HouseObject, Observation, np.ndarray]]:
    """(object, observation, its true mask) for every object of a house from up to
    `views_per_object` of its viewing poses (drawn by the house, the object and `seed`), rendered
    at size x size with RGB and segmentation; views where the object's mask covers fewer than
    MIN_PIXELS pixels are left out."""
    from hiprl.sim.house import HouseSimulator  # rendering needs MuJoCo; naming does not

    layout = load_house(scene)
    with HouseSimulator(layout, width=size, height=size) as sim:
        for obj in layout.objects:
            poses = viewing_poses(layout, obj.object_id)
            rng = np.random.default_rng([zlib.crc32(scene.encode()), zlib.crc32(obj.object_id.encode()), seed])
            for index in rng.permutation(len(poses))[:views_per_object]:
                observation = sim.reset(seed, pose=poses[index], modalities=("rgb", "segmentation"))
                # By id, not by the layout's order: the image may hold other instances (doorways).
                mask = observation.segmentation == observation.instance_ids.index(obj.object_id)
                if int(mask.sum()) >= MIN_PIXELS:
                    yield obj, observation, mask


def house_views(scene: str, views_per_object: int = VIEWS_PER_OBJECT, seed: int = 0,
                size: int = IMAGE_SIZE) -> list[ColourView]:
    """The colour feature of every view `object_views` gives, labelled with the object's colour."""
    return [ColourView(scene, obj.object_id, obj.object_type, obj.colour, colour_feature(observation.rgb[mask]),
                       int(mask.sum()))
            for obj, observation, mask in object_views(scene, views_per_object, seed, size)]


def split_views(split: str, houses: int, views_per_object: int = VIEWS_PER_OBJECT, seed: int = 0,
                size: int = IMAGE_SIZE, progress: bool = True) -> list[ColourView]:
    """`house_views` of the first `houses` houses of a split, with a progress bar."""
    from tqdm import tqdm

    names = [house_name(split, index) for index in range(houses)]
    return [view for scene in tqdm(names, desc=f"{split} houses", unit="house", disable=not progress)
            for view in house_views(scene, views_per_object, seed, size)]


def accuracy(namer: ColourNamer, views: Sequence[ColourView]) -> float:
    """The fraction of views whose colour the namer names."""
    named = namer.names(np.array([view.feature for view in views]))
    return float(np.mean([name == view.colour for name, view in zip(named, views)]))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m hiprl.perception.colour",
                                     description="Fit the colour namer on rendered training houses.")
    commands = parser.add_subparsers(dest="command", required=True)
    fitting = commands.add_parser("fit", help="render training houses, fit the namer, write its table")
    fitting.add_argument("--houses", type=int, default=200, help="training houses, from house-train-0")
    fitting.add_argument("--views-per-object", type=int, default=VIEWS_PER_OBJECT)
    fitting.add_argument("--seed", type=int, default=0, help="draws each object's viewing poses")
    fitting.add_argument("--out", type=Path, default=SHIPPED_TABLE, help="JSON table to write")
    args = parser.parse_args(argv)
    if args.houses < 1 or args.views_per_object < 1:
        parser.error("--houses and --views-per-object must be positive")
    views = split_views("train", args.houses, args.views_per_object, args.seed)
    namer = fit(np.array([view.feature for view in views]), [view.colour for view in views])
    fitted = accuracy(namer, views)
    provenance = {"made_by": f"python -m hiprl.perception.colour fit --houses {args.houses} "
                             f"--views-per-object {args.views_per_object} --seed {args.seed}",
                  "fitting_set": {"split": "train", "houses": args.houses, "views_per_object": args.views_per_object,
                                  "seed": args.seed, "image_size": IMAGE_SIZE, "views": len(views),
                                  "accuracy": round(fitted, 4)}}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(provenance | namer.to_json(), indent=1) + "\n")
    print(f"{args.out}: {len(views)} views of {args.houses} training houses, {fitted:.1%} named right")


if __name__ == "__main__":
    main()
