"""The construct grammar on its own: the normative layout, reusable by other tools."""

import subprocess
import sys

import pytest
from construct import ConstError, ConstructError, TerminatedError

from rtmschema import grammar
from rtmschema.grammar import RtmFile

from conftest import CORPUS, PLAIN, needs_corpus, plain_params, tree_env


@needs_corpus
@plain_params()
def test_parse_build_round_trip(path):
    data = path.read_bytes()
    tree = RtmFile.parse(data)
    assert RtmFile.build(tree) == data
    assert len(tree.BoneNames) == tree.nBones
    assert len(tree.Frames) == tree.nFrames
    assert all(len(f.Components) == tree.nBones for f in tree.Frames)


@needs_corpus
def test_mdat_block_parsed():
    tree = RtmFile.parse((CORPUS / "MrClock8163__armaio__animation.rtm").read_bytes())
    assert tree.Mdat.nProperties == 2
    assert [(p.Name, p.Value) for p in tree.Mdat.Properties] == [("Step", "Sound"), ("Test", "Prop")]
    assert tree.Mdat.Properties[0].Phase == pytest.approx(0.2105263)
    assert (tree.nFrames, tree.nBones) == (2, 4)


@needs_corpus
def test_junk_after_nul_is_kept():
    # Most real files carry junk after the NUL; the grammar keeps the raw field.
    junky = [p for p in PLAIN
             if any(n.split(b"\0", 1)[1].strip(b"\0") for n in RtmFile.parse(p.read_bytes()).BoneNames)]
    assert junky, "the corpus should hold files with junk after the NUL"


def test_grammar_refuses_bad_signature_and_trailing_bytes():
    good = RtmFile.build(dict(Mdat=None, Vertex=dict(x=0, y=0, z=0), nFrames=0, nBones=0,
                              BoneNames=[], Frames=[]))
    assert good == grammar.SIGNATURE + bytes(20)
    with pytest.raises(ConstError):
        RtmFile.parse(b"RTM_0102" + bytes(20))
    with pytest.raises(TerminatedError):
        RtmFile.parse(good + b"\0")


_EMPTY = dict(Vertex=dict(x=0, y=0, z=0), nFrames=0, nBones=0, BoneNames=[], Frames=[])


def _mdat(*properties):
    return dict(Reserved=0, nProperties=len(properties),
                Properties=[dict(Phase=0.5, Name=name, Value="") for name in properties])


def test_an_mdat_block_that_cannot_be_built_is_an_error_not_left_out():
    """construct's Optional builds a failing block as nothing: the file came out
    without its properties, and no error said so."""
    built = RtmFile.build(dict(_EMPTY, Mdat=_mdat("StepSound")))
    assert RtmFile.parse(built).Mdat.Properties[0].Name == "StepSound"
    assert RtmFile.build(dict(_EMPTY, Mdat=None)) == grammar.SIGNATURE + bytes(20)
    for bad in (_mdat("x" * 256), _mdat(b"bytes"), dict(_mdat("a"), nProperties=2)):
        with pytest.raises(ConstructError) as info:
            RtmFile.build(dict(_EMPTY, Mdat=bad))
        assert "Mdat" in info.value.path
    with pytest.raises(ConstructError):
        RtmFile.build(dict(_EMPTY, Mdat=_mdat("\u65e5")))  # not latin-1


def test_a_damaged_mdat_block_is_its_own_fault():
    """Optional would read a broken block as none, and fail at the signature after it."""
    built = RtmFile.build(dict(_EMPTY, Mdat=_mdat("StepSound")))
    with pytest.raises(ConstructError) as info:
        RtmFile.parse(built[:20])
    assert "Mdat" in info.value.path
    rest = built[len(grammar.RtmMdat.build(_mdat("StepSound"))):]
    assert RtmFile.parse(rest).Mdat is None and RtmFile.build(RtmFile.parse(rest)) == rest


def test_grammar_imports_only_construct():
    code = ("import sys; from rtmschema.grammar import RtmFile; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'numpy', 'yaml'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=tree_env())
    assert out.stdout.strip() == "[]"


def test_spec_field_names():
    names = lambda s: [sc.name for sc in s.subcons if sc.name]
    assert names(RtmFile) == ["Mdat", "Signature", "Vertex", "nFrames", "nBones", "BoneNames", "Frames"]
    assert names(grammar.RtmFrame) == ["FrameTime", "Components"]
    assert names(grammar.RtmComponent) == ["BoneName", "Transform"]
    assert names(grammar.Transform) == ["Triplet"]
    assert names(grammar.XYZTriplet) == ["x", "y", "z"]
