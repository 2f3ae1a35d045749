"""labkit.envmap.software: the lecture's rotations and camera, its meshes, and the
reflection traced on the CPU."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import envmap as E


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# -- meshes, matrices and the software reflection ----------------------------------------
def test_rotation_and_look_at():
    R = E.rotation_xyz([10, 20, 30])
    assert np.allclose(R @ R.T, np.eye(3)) and np.isclose(np.linalg.det(R), 1)
    V = E.look_at([1, 2, 3], [0, 0, 0])
    assert np.allclose(V @ [1, 2, 3, 1], [0, 0, 0, 1])
    with pytest.raises(ValueError, match="up must not be parallel"):
        E.look_at([0, 1, 0], [0, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="theta must be three angles"):
        E.rotation_xyz([1, 2])


def test_meshes():
    v, f, n = E.unit_cube()
    assert np.allclose(np.abs(v).max(), 0.5) and np.allclose(np.linalg.norm(n, axis=1), 1)
    # every triangle's normal agrees with the flat normal (outward winding)
    cross = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    assert np.all(np.sum(cross * n[f[:, 0]], axis=1) > 0)
    v, f, n = E.tetrahedron_sphere(3)
    assert f.shape == (256, 3) and np.allclose(v, n)
    with pytest.raises(ValueError, match="subdivisions must be an integer"):
        E.tetrahedron_sphere(9)


SIX = np.array([(255, 0, 0), (0, 255, 0), (0, 0, 255), (0, 255, 255), (255, 255, 0),
                (255, 0, 255)], np.uint8).reshape(6, 1, 1, 3)


def test_software_reflection_frame0_is_a_yellow_square():
    image = E.software_reflection(*E.unit_cube(), SIX)
    yellow = np.all(image == (255, 255, 0), axis=-1)
    rows, cols = np.nonzero(yellow)
    assert yellow.sum() == 128 * 128
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (192, 319, 192, 319)
    assert np.all(image[~yellow] == 255)


def test_software_reflection_errata_at_30_degrees():
    """The lecture's erratum: at θx = 30° the centre of the front face reflects −Y (cyan);
    the lecture's untransposed normal matrix makes it +Z (yellow)."""
    model = E.rotation_xyz([30, 0, 0])
    centre = model @ [0, 0, 0.5]
    row = round(256 - centre[1] * 128 - 0.5)
    right = E.software_reflection(*E.unit_cube(), SIX, model=model)
    coded = E.software_reflection(*E.unit_cube(), SIX, model=model, normal_matrix=model.T)
    assert right[row, 256].tolist() == [0, 255, 255]
    assert coded[row, 256].tolist() == [255, 255, 0]


def test_software_reflection_sphere_centre_shows_the_face_behind_the_camera():
    v, f, n = E.tetrahedron_sphere(3)
    image = E.software_reflection(v, f, n, SIX, eye=(0, 0, 3), ortho=None, view_angle=40,
                                  size=(64, 64), background="skybox")
    assert image[32, 32].tolist() == [255, 255, 0]      # +z, behind the camera
    assert image[1, 1].tolist() == [255, 0, 255]        # the sky straight ahead: -z


def test_software_reflection_student_functions_plug_in():
    calls = []

    def my_reflect(I, N):
        calls.append(I.shape)
        return E.reflect(I, N)

    image = E.software_reflection(*E.unit_cube(), SIX, size=(32, 32), reflect=my_reflect,
                                  sample=lambda faces, R: E.sample_cube(faces, R))
    assert calls and image[16, 16].tolist() == [255, 255, 0]


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(space="object"), "space must be one of"),
    (dict(ortho=0.0), "ortho must be > 0"),
    (dict(model=np.eye(2)), "model must be 3×3 or 4×4"),
    (dict(background="sky"), "background must be one of"),
])
def test_software_reflection_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        E.software_reflection(*E.unit_cube(), SIX, size=(8, 8), **kwargs)


def test_software_reflection_bad_mesh():
    v, f, n = E.unit_cube()
    with pytest.raises(ValueError, match="triangles must index vertices"):
        E.software_reflection(v, f + 100, n, SIX, size=(8, 8))
    with pytest.raises(ValueError, match="normals must contain unit vectors"):
        E.software_reflection(v, f, 2 * n, SIX, size=(8, 8))
