"""Generated animations round trip: 0 frames, 0 bones, 31-character names, odd floats."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import rtmschema
from rtmschema import Animation, Property

names = st.text(st.characters(min_codepoint=1, max_codepoint=255), min_size=1, max_size=31)
f32 = st.floats(width=32, allow_nan=True, allow_infinity=True, allow_subnormal=True)
raw32 = st.integers(0, 2**32 - 1).map(lambda u: np.array([u], np.uint32).view(np.float32)[0])


@st.composite
def animations(draw):
    bones = tuple(draw(st.lists(names, max_size=6, unique=True)))
    n_frames = draw(st.integers(0, 5))
    floats = st.one_of(f32, raw32)  # raw32 gives any NaN payload
    times = draw(hnp.arrays(np.float32, n_frames, elements=floats))
    transforms = draw(hnp.arrays(np.float32, (n_frames, len(bones), 4, 3), elements=floats))
    displacement = draw(hnp.arrays(np.float32, 3, elements=floats))
    props = draw(st.lists(st.tuples(st.floats(width=32), st.text(st.characters(max_codepoint=255), max_size=20),
                                    st.text(st.characters(max_codepoint=255), max_size=20)), max_size=4))
    return Animation(bones, times, transforms, displacement, [Property(*p) for p in props])


@settings(max_examples=200, deadline=None)
@given(animations())
def test_generated_round_trip(anim):
    data = rtmschema.dumps(anim)
    back = rtmschema.loads(data)
    assert back == anim
    assert back.bones == anim.bones
    assert back.transforms.tobytes() == anim.transforms.tobytes()
    assert rtmschema.dumps(back) == data
    assert data.startswith(b"RTM_MDAT") == bool(anim.properties)


@settings(max_examples=100, deadline=None)
@given(animations(), st.data())
def test_raw_name_junk_round_trips(anim, data):
    """Any bytes after the NUL, in the header and in every frame, survive."""
    raw = bytearray(rtmschema.dumps(anim))
    frame = 4 + 80 * anim.n_bones
    # the plain part is the file's tail (a property may hold the bytes RTM_0101 too)
    start = len(raw) - (32 * anim.n_bones + anim.n_frames * frame)
    assert raw[start - 28:start - 20] == b"RTM_0101"
    fields = [start + 32 * b for b in range(anim.n_bones)]
    fields += [start + 32 * anim.n_bones + f * frame + 4 + 80 * b
               for f in range(anim.n_frames) for b in range(anim.n_bones)]
    for at in fields:
        end = raw.index(0, at) if 0 in raw[at:at + 32] else at + 32
        junk = data.draw(st.binary(min_size=at + 32 - end - 1, max_size=at + 32 - end - 1)) if end < at + 32 else b""
        raw[end + 1:at + 32] = junk
    loaded = rtmschema.loads(bytes(raw))
    assert loaded.bones == anim.bones
    assert rtmschema.dumps(loaded) == bytes(raw)
