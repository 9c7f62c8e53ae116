"""The numpy engine is derived from the grammar and agrees with it byte for byte."""

import numpy as np
import pytest

import rtmschema
from rtmschema import grammar, layout
from rtmschema.grammar import RtmFile

from conftest import PLAIN, make_animation, needs_corpus, plain_params


@pytest.mark.parametrize("n_bones", [0, 1, 65, 171])
def test_dtype_sizes_match_grammar(n_bones):
    assert layout.frame_dtype(n_bones).itemsize == grammar.RtmFrame.sizeof(nBones=n_bones)
    assert layout.names_dtype(n_bones).itemsize == grammar.NAME_SIZE * n_bones
    header = [sc for sc in RtmFile.subcons if sc.name in layout.HEADER.names]
    assert layout.HEADER.names == ("Signature", "Vertex", "nFrames", "nBones")
    assert layout.HEADER.itemsize == sum(sc.sizeof() for sc in header) == 28


def test_dtype_offsets_follow_grammar_order():
    frame = layout.frame_dtype(2)
    assert frame.names == ("FrameTime", "Components")
    component = frame["Components"].base
    assert component.names == ("BoneName", "Transform")
    assert component.fields["Transform"][1] == 32
    assert layout.field_offset(frame, ["components", 1, "transform"]) == 4 + 80 + 32
    assert layout.data_path(frame, 4 + 80 + 33) == ["components", 1, "transform"]
    assert layout.data_path(frame, 2) == ["time"]


def agree(data: bytes) -> None:
    """Both engines read the same values, and build the same bytes."""
    tree = RtmFile.parse(data)
    anim = rtmschema.loads(data)
    assert anim.bones == tuple(n.split(b"\0", 1)[0].decode("latin-1") for n in tree.BoneNames)
    assert anim.n_frames == tree.nFrames
    want_times = np.array([f.FrameTime for f in tree.Frames], np.float32)
    assert want_times.tobytes() == anim.times.tobytes()
    want_tr = np.array([[[[t.x, t.y, t.z] for t in c.Transform.Triplet] for c in f.Components]
                        for f in tree.Frames], np.float32).reshape(anim.transforms.shape)
    assert want_tr.tobytes() == anim.transforms.tobytes()
    assert np.array([tree.Vertex.x, tree.Vertex.y, tree.Vertex.z], np.float32).tobytes() \
        == anim.displacement.tobytes()
    assert anim.preserved.names.tobytes() == b"".join(tree.BoneNames)
    assert anim.preserved.frame_names.tobytes() == b"".join(
        c.BoneName for f in tree.Frames for c in f.Components)
    props = tree.Mdat.Properties if tree.Mdat else []
    assert [(p.Name, p.Value) for p in props] == [(p.name, p.value) for p in anim.properties]
    assert rtmschema.dumps(anim) == RtmFile.build(tree) == data


@needs_corpus
@plain_params()
def test_engines_agree_on_corpus(path):
    agree(path.read_bytes())


@pytest.mark.parametrize("frames,bones,props", [(0, 0, 0), (1, 1, 0), (5, 3, 2), (40, 65, 1)])
def test_engines_agree_on_generated(frames, bones, props):
    anim = make_animation(frames, bones, seed=frames,
                          properties=[(i / 4, f"P{i}", "v" * i) for i in range(props)])
    agree(rtmschema.dumps(anim))
