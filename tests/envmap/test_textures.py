"""labkit.envmap.textures: the lecture's six-colour cube, the labelled room, the lat-long sky."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import envmap
from labkit.envmap.textures import (
    FACE_COLOURS,
    latlong_sky,
    room_faces,
    six_colour_faces,
)


def test_six_colour_faces_are_the_lectures():
    faces = six_colour_faces()
    assert faces.shape == (6, 1, 1, 3) and faces.dtype == np.uint8
    assert faces[:, 0, 0].tolist() == [list(c) for c in FACE_COLOURS]
    assert FACE_COLOURS[0] == (255, 0, 0) and FACE_COLOURS[5] == (255, 0, 255)


@pytest.mark.parametrize("face", range(6))
def test_room_face_keeps_its_wall_colour(face):
    faces = room_faces(64)
    typical = np.median(faces[face].reshape(-1, 3), axis=0)
    colour = np.array(FACE_COLOURS[face])
    # the light tint of the wall colour: bright where the lecture's colour is 255
    assert np.all((typical > 200) == (colour == 255))


def test_room_faces_are_labelled_and_cached_copies():
    a, b = room_faces(64), room_faces(64)
    assert a is not b and np.array_equal(a, b)
    a[:] = 0
    assert room_faces(64).max() > 0                     # the cache was not changed
    dark = (room_faces(64)[4].max(axis=-1) < 40).mean()   # the name's letters and grid
    assert 0.003 < dark < 0.3
    with pytest.raises(ValueError, match="size must be an integer >= 8"):
        room_faces(4)


def test_room_faces_name_reads_from_inside():
    """The label is mirrored in the stored face (seen from outside)."""
    from PIL import Image, ImageDraw, ImageFont

    face = room_faces(128)[4]
    font = ImageFont.load_default(size=32)
    probe = Image.new("L", (128, 128), 255)
    ImageDraw.Draw(probe).text((64, 64), "+Z", fill=0, font=font, anchor="mm")
    text = np.asarray(probe) < 128
    label = face.max(axis=-1) < 60
    mirrored = (label & text[:, ::-1]).sum()
    straight = (label & text).sum()
    assert mirrored > 1.5 * straight


def test_latlong_sky():
    sky = latlong_sky(32)
    assert sky.shape == (32, 64, 3)
    up = envmap.sample_latlong(sky, [0, 1, 0])
    down = envmap.sample_latlong(sky, [0, -1, 0])
    assert up[2] > down[2] + 50
    with pytest.raises(ValueError, match="height must be an integer >= 8"):
        latlong_sky(2)
