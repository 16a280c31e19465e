"""Volume morphing: feature-driven 3D space warp and the two rendering orders."""

import numpy as np
import pytest
from scipy import ndimage
from scipy.spatial.transform import Rotation

from anim_course.morphing.volume import (
    blend_then_render,
    render_then_dissolve,
    render_volume,
    rotation_between,
    solid_volume,
    volume_map,
    volume_morph,
    volume_warp,
)

SHAPE = (24, 24, 24)
FA = np.array([[[12, 6, 12], [12, 14, 12]], [[6, 10, 12], [16, 10, 13]]], float)
FB = np.array([[[12, 10, 12], [13, 18, 12]], [[7, 14, 11], [17, 15, 12]]], float)


@pytest.fixture(scope="module")
def vols():
    A = solid_volume(SHAPE, "sphere", center=(12, 10, 12), radius=5)
    B = solid_volume(SHAPE, "box", center=(12, 14, 12), radius=4)
    return A, B


def test_rotation_between_is_a_rotation_taking_d0_to_d1():
    rng = np.random.default_rng(0)
    d0, d1 = rng.normal(size=(20, 3)), rng.normal(size=(20, 3))
    d1[0] = -d0[0]                     # opposite directions too
    R = rotation_between(d0, d1)
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0)
    u0 = d0 / np.linalg.norm(d0, axis=1, keepdims=True)
    u1 = d1 / np.linalg.norm(d1, axis=1, keepdims=True)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", R, u0), u1, atol=1e-12)


def test_identical_features_give_identity(vols):
    A, _ = vols
    grid = np.moveaxis(np.indices(SHAPE, dtype=float), 0, -1)
    assert np.array_equal(volume_map(SHAPE, FA, FA), grid)
    np.testing.assert_allclose(volume_warp(A, FA, FA), A, atol=1e-12)


def test_single_feature_pair_of_equal_length_is_rigid(vols):
    A, _ = vols
    # one segment fixes the rotation up to a twist about it: the warp uses the smallest
    # rotation between the two directions, so build the rigid motion from that one
    dst = np.array([[[10.0, 9.0, 11.0], [14.0, 15.0, 12.0]]])
    turned = Rotation.from_euler("xyz", [20, -35, 50], degrees=True).apply(dst[0, 1] - dst[0, 0])
    R = rotation_between(dst[0, 1] - dst[0, 0], turned)[0]
    assert np.degrees(np.arccos((np.trace(R) - 1) / 2)) > 20
    shift = np.array([1.5, -2.0, 0.7])
    src = dst @ R.T + shift                      # source = R · destination + shift
    M = volume_map(SHAPE, src, dst)
    grid = np.moveaxis(np.indices(SHAPE, dtype=float), 0, -1)
    np.testing.assert_allclose(M, grid @ R.T + shift, atol=1e-9)
    ours = volume_warp(A, src, dst)
    ref = ndimage.affine_transform(A, R, offset=shift, order=1, mode="constant")
    np.testing.assert_allclose(ours, ref, atol=1e-9)


def test_morph_ends_reproduce_inputs(vols):
    A, B = vols
    np.testing.assert_allclose(volume_morph(A, B, FA, FB, 0.0).blended, A, atol=1e-12)
    np.testing.assert_allclose(volume_morph(A, B, FA, FB, 1.0).blended, B, atol=1e-12)
    m = volume_morph(A, B, FA, FB, 0.4)
    np.testing.assert_allclose(m.blended, 0.6 * m.warped_a + 0.4 * m.warped_b)
    np.testing.assert_allclose(m.features, 0.6 * FA + 0.4 * FB)


def test_warp_moves_the_feature_region_with_the_feature(vols):
    A, _ = vols
    m = volume_morph(A, A, FA, FB, 1.0)     # A warped all the way onto B's features
    com_before = np.array(ndimage.center_of_mass(A))
    com_after = np.array(ndimage.center_of_mass(m.warped_a))
    shift = (FB - FA).reshape(-1, 3).mean(0)
    assert np.linalg.norm(com_after - com_before - shift) < 1.5


def test_render_opacity_and_lambert_shading():
    v = solid_volume((32, 32, 32), "sphere", radius=10)
    img, alpha = render_volume(v, light=(-1, 0, 0), kappa=3.0)
    assert alpha[16, 16] > 0.999 and alpha[0, 0] < 1e-9
    assert np.allclose(img[0, 0], 1.0)                    # background
    # light towards the viewer: the centre of the disc (normal facing it) is brightest
    inner = alpha > 0.99
    assert img[16, 16, 0] >= img[..., 0][inner].max() - 0.05
    img2, _ = render_volume(v, light=(-1, 1, 0), kappa=3.0)
    assert img2[20, 16, 0] > img2[12, 16, 0]              # lit side brighter


def test_render_then_dissolve_ghosts_and_blend_then_render_does_not():
    """Two opaque objects that do not overlap in the image: a double exposure."""
    A = solid_volume(SHAPE, "sphere", center=(12, 7, 12), radius=4)
    B = solid_volume(SHAPE, "sphere", center=(12, 17, 12), radius=4)
    F = np.array([[[12, 2, 12], [12, 22, 12]]], float)
    m = volume_morph(A, B, F, F, 0.5)               # no alignment: just blending
    _, a1 = render_then_dissolve(m, kappa=8.0)
    _, a2 = blend_then_render(m, kappa=8.0)
    half = lambda a: ((a > 0.2) & (a < 0.8)).sum()   # see-through pixels  # noqa: E731
    assert half(a1) > 5 * max(1, half(a2))
    assert a2.max() > 0.95 and a1.max() < 0.55
    # at t = 0 the two orders agree
    m0 = volume_morph(A, B, F, F, 0.0)
    np.testing.assert_allclose(render_then_dissolve(m0)[0], blend_then_render(m0)[0])


def test_volume_bad_input(vols):
    A, B = vols
    with pytest.raises(ValueError, match="same shape"):
        volume_morph(A, B[:-1], FA, FB, 0.5)
    with pytest.raises(ValueError, match="same number of features"):
        volume_morph(A, B, FA, FB[:1], 0.5)
    bad = FA.copy()
    bad[0, 1] = bad[0, 0]
    with pytest.raises(ValueError, match="zero-length"):
        volume_morph(A, B, bad, FB, 0.5)
    with pytest.raises(ValueError, match=r"\(n, 2, 3\)"):
        volume_warp(A, FA[..., :2], FB[..., :2])
    with pytest.raises(ValueError, match="`t`"):
        volume_morph(A, B, FA, FB, 1.2)
    with pytest.raises(ValueError, match="kind"):
        solid_volume(SHAPE, "cone")


def test_colour_volumes_blend_density_and_colour():
    rho_a = solid_volume(SHAPE, "sphere", center=(8, 12, 12), radius=4)
    rho_b = solid_volume(SHAPE, "box", center=(16, 12, 12), radius=4)
    A = np.concatenate([rho_a[..., None], rho_a[..., None] * [1.0, 0.0, 0.0]], axis=-1)
    B = np.concatenate([rho_b[..., None], rho_b[..., None] * [0.0, 0.0, 1.0]], axis=-1)
    F = np.array([[[12, 2, 12], [12, 22, 12]]], float)
    img_a, _ = blend_then_render(volume_morph(A, B, F, F, 0.0), light=(-1, 0, 0), kappa=6.0)
    assert img_a[12, 12, 0] > 0.8 and img_a[12, 12, 2] < 0.1        # red sphere in front
    img, _ = blend_then_render(volume_morph(A, B, F, F, 0.5), light=(-1, 0, 0), kappa=6.0)
    # the blended sphere (nearer the viewer) still hides most of the box behind it ...
    assert img[12, 12, 0] > img[12, 12, 2]
    dis, _ = render_then_dissolve(volume_morph(A, B, F, F, 0.5), light=(-1, 0, 0), kappa=6.0)
    # ... while the dissolved images show both objects at half strength
    np.testing.assert_allclose(dis[12, 12, 0], dis[12, 12, 2], atol=0.1)
    with pytest.raises(ValueError, match="4 channels"):
        blend_then_render(volume_morph(A[..., :2], B[..., :2], F, F, 0.5))
