import numpy as np
import pytest

from hiprl.perception.colour import FEATURE_SIZE, ColourNamer, colour_feature, colour_pixels, fit, house_views
from hiprl.sim.house_layout import COLOUR_RGB, COLOURS


def material_pixels(colour: str, count: int = 60) -> np.ndarray:
    return np.tile(np.round(np.array(COLOUR_RGB[colour]) * 255).astype(np.uint8), (count, 1))


def shaded_view(colour: str, rng: np.random.Generator) -> np.ndarray:
    """An object of a colour as a render shows it: three faces, each lit by its own factor, of
    random shares of the mask, with a little noise."""
    faces = rng.dirichlet(np.ones(3)) * 200
    light = rng.uniform(0.5, 1.0, size=3)
    material = np.array(COLOUR_RGB[colour]) * 255
    pixels = np.concatenate([np.tile(material * factor, (max(int(n), 1), 1)) for n, factor in zip(faces, light)])
    return np.clip(pixels + rng.normal(0, 2, pixels.shape), 0, 255).astype(np.uint8)


def test_the_shipped_namer_names_pure_material_colours():
    namer = ColourNamer.load()
    assert {colour: namer.name(colour_feature(material_pixels(colour))) for colour in COLOURS} == \
        {colour: colour for colour in COLOURS}


def test_a_fitted_namer_recovers_the_colours_of_shaded_pixels():
    rng = np.random.default_rng(0)
    training = [(colour, shaded_view(colour, rng)) for colour in COLOURS for _ in range(40)]
    namer = fit(np.array([colour_feature(pixels) for _, pixels in training]), [colour for colour, _ in training])
    test = [(colour, shaded_view(colour, rng)) for colour in COLOURS for _ in range(20)]
    right = [namer.name(colour_feature(pixels)) == colour for colour, pixels in test]
    assert np.mean(right) >= 0.95


def test_a_predicted_masks_colour_is_read_inside_its_rim():
    # A grey object's mask that bleeds a pixel onto the white wall all round it.
    rgb = np.tile(material_pixels("white", 1), (12, 12, 1)).reshape(12, 12, 3)
    rgb[3:9, 3:9] = material_pixels("grey", 1)
    mask = np.zeros((12, 12), dtype=bool)
    mask[2:10, 2:10] = True
    namer = ColourNamer.load()
    assert namer.name(colour_feature(rgb[mask])) == "white"  # the rim is over a third of the mask
    assert namer.name(colour_feature(colour_pixels(rgb, mask))) == "grey"
    # A mask too thin to have an interior of enough pixels is read whole.
    sliver = np.zeros((12, 12), dtype=bool)
    sliver[5, 1:11] = True
    assert (colour_pixels(rgb, sliver) == rgb[sliver]).all()


def test_the_feature_is_fixed_size_in_unit_range_and_ignores_pixel_order():
    pixels = np.random.default_rng(1).integers(0, 256, (37, 3), dtype=np.uint8)
    feature = colour_feature(pixels)
    assert len(feature) == FEATURE_SIZE and all(0.0 <= value <= 1.0 for value in feature)
    assert colour_feature(pixels[::-1]) == feature


def test_an_empty_or_malformed_pixel_set_is_a_clear_error():
    with pytest.raises(ValueError, match="at least one pixel") as error:
        colour_feature(np.zeros((0, 3), dtype=np.uint8))
    assert "\n" not in str(error.value)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        colour_feature(np.zeros((4, 4, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        colour_feature(np.full((4, 3), 0.5))


def test_the_shipped_table_loads_once_and_names_only_eqa_colours():
    namer = ColourNamer.load()
    assert ColourNamer.load() is namer
    assert set(namer.colours) == set(COLOURS)
    features = np.random.default_rng(2).uniform(0, 1, (200, FEATURE_SIZE))
    assert {namer.name(feature) for feature in features} <= set(COLOURS)


def test_a_table_of_another_feature_is_refused():
    table = ColourNamer.load().to_json()
    table["feature"]["percentiles"] = [50]
    with pytest.raises(ValueError, match="refit"):
        ColourNamer.from_json(table)


def test_the_namer_names_most_objects_of_an_unseen_house():
    # One view per object; over every unseen house's views it is right for about 98% of them
    # (benchmarks/perception/colour.md), the misses mostly plants, whose leaves hide the pot.
    views = house_views("house-unseen-0", views_per_object=1)
    namer = ColourNamer.load()
    right = [namer.name(view.feature) == view.colour for view in views]
    assert len(views) >= 10 and np.mean(right) >= 0.85
