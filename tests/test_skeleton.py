import pickle
from pathlib import Path

import numpy as np
import pytest

from rtmschema.errors import RtmError
from rtmschema.config.modelcfg import ConfigError
from rtmschema.skeleton import Skeleton, SkeletonError

DATA = Path(__file__).parent / "data"
TSV = Path(__file__).parents[1] / "rtmschema" / "data" / "ofp2_manskeleton.tsv"


def tsv_rows() -> list[list[str]]:
    return [line.split("\t") for line in TSV.read_text().splitlines()[1:]]


# --- construction ----------------------------------------------------------------------


def test_attributes_in_input_order() -> None:
    sk = Skeleton("S", [("Root", ""), ("Child", "Root"), ("Other", None), ("Leaf", "child")])
    assert sk.name == "S"
    assert sk.bones == ("Root", "Child", "Other", "Leaf")
    assert sk.parents == (None, "Root", None, "Child")  # parents in the skeleton's spelling
    assert sk.parent_indices.tolist() == [-1, 0, -1, 1]
    assert sk.parent_indices.dtype == np.intp
    assert len(sk) == 4


def test_children_before_parents_are_reordered() -> None:
    sk = Skeleton("S", [("hand", "arm"), ("z", ""), ("arm", "spine"), ("spine", ""), ("head", "spine")])
    assert sk.bones == ("spine", "arm", "hand", "z", "head")
    assert sk.parent_indices.tolist() == [-1, 0, 1, -1, 0]
    assert all(p < i for i, p in enumerate(sk.parent_indices))


def test_case_insensitive_lookup() -> None:
    sk = Skeleton("S", [("Pelvis", ""), ("Spine", "pelvis")])
    assert "pelvis" in sk and "SPINE" in sk
    assert "neck" not in sk and 3 not in sk
    assert (sk.index("PELVIS"), sk.index("spine")) == (0, 1)
    assert sk.canonical("sPiNe") == "Spine"
    assert sk.canonical("neck") is None
    with pytest.raises(KeyError, match="no bone 'neck' in skeleton 'S'"):
        sk.index("neck")


def test_lower_copy() -> None:
    sk = Skeleton("Man", [("Pelvis", ""), ("Spine", "Pelvis")])
    low = sk.lower()
    assert (low.name, low.bones, low.parents) == ("Man", ("pelvis", "spine"), (None, "pelvis"))
    assert sk.bones == ("Pelvis", "Spine")


def test_immutable() -> None:
    sk = Skeleton("S", [("a", "")])
    with pytest.raises(AttributeError):
        sk.name = "T"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        del sk.bones
    with pytest.raises(ValueError):
        sk.parent_indices[0] = 5


def test_equality_hash_and_pickle() -> None:
    a = Skeleton("S", [("a", ""), ("b", "a")])
    b = Skeleton("S", [("b", "a"), ("a", None)])
    assert a == b and hash(a) == hash(b)
    assert a != Skeleton("T", [("a", ""), ("b", "a")])
    clone = pickle.loads(pickle.dumps(a))
    assert clone == a and clone.parent_indices.tolist() == [-1, 0]


@pytest.mark.parametrize(
    ("bones", "message"),
    [
        ([("a", "b"), ("b", "c"), ("c", "a")], "the parents form a cycle (bone -> parent): a -> b -> c -> a"),
        ([("r", ""), ("a", "A")], "the parents form a cycle (bone -> parent): a -> a"),
        ([("a", ""), ("b", "nope")], "the parent 'nope' of bone 'b' is not a bone of the skeleton"),
        ([("Spine", ""), ("spine", "")], "bone 'spine' is listed twice (as 'Spine'"),
        ([("", "")], "an empty bone name"),
    ],
)
def test_errors(bones: list[tuple[str, str]], message: str) -> None:
    with pytest.raises(SkeletonError) as info:
        Skeleton("S", bones)
    assert isinstance(info.value, RtmError)
    assert str(info.value).startswith(f"skeleton 'S': {message}")


# --- builtin ---------------------------------------------------------------------------


def test_builtin_man_skeleton() -> None:
    sk = Skeleton.builtin("ofp2_MANSKELETON")
    rows = tsv_rows()
    assert sk.name == "OFP2_ManSkeleton"
    assert len(sk) == len(rows) == 103
    assert sk.bones == tuple(bone for bone, _ in rows)  # the file is already parents-first
    assert sk.parents == tuple(parent or None for _, parent in rows)
    assert sk.bones[:3] == ("Pelvis", "Spine", "Spine1")
    assert sk.parents[sk.index("head")] == "neck1"
    assert sk.bones[sk.parent_indices[sk.index("RightHandThumb3")]] == "RightHandThumb2"
    assert sk.parent_indices.tolist().count(-1) == 1
    assert Skeleton.builtin("OFP2_ManSkeleton") is sk  # loaded once


def test_builtin_names_and_unknown() -> None:
    assert Skeleton.builtin_names() == ("OFP2_ManSkeleton",)
    with pytest.raises(SkeletonError, match="no builtin skeleton 'Woman'; there are: OFP2_ManSkeleton"):
        Skeleton.builtin("Woman")


# --- model.cfg -------------------------------------------------------------------------


def test_from_model_cfg_by_name_ignoring_case() -> None:
    sk = Skeleton.from_model_cfg(DATA / "vehicle_model.cfg", "turret_skeleton")
    assert sk.name == "Turret_Skeleton"
    assert sk.bones == ("hatch", "hatch_handle", "turret", "gun", "Gun_Recoil")
    assert sk.parents == (None, "hatch", None, "turret", "gun")
    assert sk.parent_indices.tolist() == [-1, 0, -1, 2, 3]


def test_from_model_cfg_needs_a_name_when_several(tmp_path: Path) -> None:
    with pytest.raises(SkeletonError) as info:
        Skeleton.from_model_cfg(DATA / "vehicle_model.cfg")
    assert str(info.value).endswith(
        "CfgSkeletons defines: Default, Hatch_Skeleton, Turret_Skeleton, Crew_Skeleton")


def test_from_model_cfg_takes_the_only_skeleton_with_bones(tmp_path: Path) -> None:
    path = tmp_path / "model.cfg"
    path.write_text(
        'class CfgSkeletons {\n'
        '  class Default { isDiscrete = 1; skeletonInherit = ""; skeletonBones[] = {}; };\n'
        '  class Door_Skeleton: Default { skeletonBones[] = {"door", "", "handle", "door"}; };\n'
        '};\n'
    )
    sk = Skeleton.from_model_cfg(path)
    assert (sk.name, sk.bones, sk.parents) == ("Door_Skeleton", ("door", "handle"), (None, "door"))


def test_from_model_cfg_reads_a_broken_skeleton_as_the_game_does(tmp_path: Path) -> None:
    # a checked folder reports these as RTM704-RTM706; --skeleton still uses the skeleton
    path = tmp_path / "model.cfg"
    path.write_text('class CfgSkeletons { class A { skeletonBones[] = '
                    '{"a", "", "A", "", "b", "nope", "c"}; }; };')
    sk = Skeleton.from_model_cfg(path, "A")
    assert (sk.bones, sk.parents) == (("a", "b", "c"), (None, None, None))


def test_repaired_says_what_it_repaired() -> None:
    sk, problems = Skeleton.repaired("S", [("a", "c"), ("b", "a"), ("c", "b"), ("d", "x")])
    assert [(code, i) for code, i, _ in problems] == [("RTM706", 3), ("RTM705", 0)]
    assert "loop: a -> c -> b -> a" in problems[1][2]
    assert sk.parent_indices.tolist().count(-1) == 2  # a and d are roots


def test_man_skeleton_written_as_model_cfg_matches_the_builtin(tmp_path: Path) -> None:
    pairs = ",\n".join(f'\t\t\t"{bone}", "{parent}"' for bone, parent in tsv_rows())
    path = tmp_path / "model.cfg"
    path.write_text(
        "class CfgSkeletons\n{\n\tclass Default\n\t{\n\t\tisDiscrete = 1;\n"
        '\t\tskeletonInherit = "";\n\t\tskeletonBones[] = {};\n\t};\n'
        f"\tclass OFP2_ManSkeleton\n\t{{\n\t\tisDiscrete = 0;\n\t\tskeletonInherit = \"\";\n"
        f"\t\tskeletonBones[] =\n\t\t{{\n{pairs}\n\t\t}};\n\t\tpivotsModel = \"\";\n\t}};\n"
        '\tclass My_ManSkeleton: OFP2_ManSkeleton\n\t{\n\t\tskeletonInherit = "OFP2_ManSkeleton";\n'
        '\t\tskeletonBones[] = {"Holster", "Pelvis"};\n\t};\n};\n'
    )
    assert Skeleton.from_model_cfg(path, "ofp2_manskeleton") == Skeleton.builtin("OFP2_ManSkeleton")
    mine = Skeleton.from_model_cfg(path, "My_ManSkeleton")
    assert len(mine) == 104
    assert mine.bones[-1] == "Holster" and mine.parent_indices[-1] == 0


# --- resolve ---------------------------------------------------------------------------


def test_resolve_builtin_and_passthrough() -> None:
    sk = Skeleton.resolve("ofp2_manskeleton")
    assert sk is Skeleton.builtin("OFP2_ManSkeleton")
    assert Skeleton.resolve(sk) is sk


def test_resolve_path_with_class() -> None:
    sk = Skeleton.resolve(f"{DATA / 'vehicle_model.cfg'}:Crew_Skeleton")
    assert sk.name == "Crew_Skeleton"
    assert sk.bones[-2:] == ("commander", "commander_head")
    assert sk.parents[-2:] == ("turret", "commander")


def test_resolve_path_without_class(tmp_path: Path) -> None:
    path = tmp_path / "model.cfg"
    path.write_text('class CfgSkeletons { class Only { skeletonBones[] = {"a", ""}; }; };')
    assert Skeleton.resolve(str(path)).bones == ("a",)


def test_resolve_a_path_object(tmp_path: Path) -> None:
    """As every other path the library takes: a pathlib.Path was an AttributeError."""
    import rtmschema

    path = tmp_path / "model.cfg"
    path.write_text('class CfgSkeletons { class Only { skeletonBones[] = {"a", ""}; }; };')
    assert Skeleton.resolve(path).bones == ("a",)
    data = rtmschema.dumps(rtmschema.Animation(("b",), np.zeros(1, np.float32), np.zeros((1, 1, 4, 3), np.float32)))
    assert [d.code for d in rtmschema.check(data, select="RTM401", skeleton=path)] == ["RTM401"]
    for spec in (5, None, ["OFP2_ManSkeleton"]):
        with pytest.raises(TypeError, match="a skeleton is a Skeleton, a builtin name or a model.cfg path"):
            Skeleton.resolve(spec)


def test_resolve_unknown_class_in_a_file() -> None:
    with pytest.raises(ConfigError, match="no skeleton 'Nope' in CfgSkeletons; it defines: Default, "):
        Skeleton.resolve(f"{DATA / 'vehicle_model.cfg'}:Nope")


@pytest.mark.parametrize("tail", ["", "1st", "Crew Skeleton"])
def test_resolve_a_file_with_no_class_name_after_the_colon(tail: str) -> None:
    # it said the file was not there: "neither a builtin nor a model.cfg file"
    spec = f"{DATA / 'vehicle_model.cfg'}:{tail}"
    with pytest.raises(SkeletonError) as info:
        Skeleton.resolve(spec)
    assert str(info.value) == f"skeleton {spec!r}: {tail!r} after ':' is not a class name (model.cfg:Class)"


@pytest.mark.parametrize("spec", ["NoSuchSkeleton", "missing/model.cfg", "missing/model.cfg:Man"])
def test_resolve_neither_builtin_nor_file(spec: str) -> None:
    with pytest.raises(SkeletonError, match="is neither a builtin .OFP2_ManSkeleton. nor a model.cfg file"):
        Skeleton.resolve(spec)
