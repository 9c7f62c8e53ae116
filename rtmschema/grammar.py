"""The RTM grammar: the normative byte layout, as construct structs.

Field names are the spec's (``../shared/spec/rtm-format.txt``); the optional
``RTM_MDAT`` block is laid out as real files show it (``format-facts.md``).
This module holds layout only: no rule logic, and it imports nothing but
construct, so other tools can reuse it::

    from rtmschema.grammar import RtmFile
    tree = RtmFile.parse(data)
    assert RtmFile.build(tree) == data

Bone-name fields are kept as their raw 32 bytes (``Bytes(32)``): real files
carry junk after the NUL, and a byte-exact round trip must keep it.
"""

from typing import Protocol

from construct import (
    Array,
    Bytes,
    Const,
    Construct,
    ExplicitError,
    Float16l,
    GreedyBytes,
    Float32l,
    If,
    Int8ul,
    Int16sl,
    Int32sl,
    Int32ul,
    NullTerminated,
    Pass,
    PascalString,
    Select,
    Struct,
    SizeofError,
    StringEncoded,
    Terminated,
    Validator,
    stream_read,
    stream_seek,
    stream_tell,
    stream_write,
    this,
)

#: Size of every bone-name field, in the header and in each component.
NAME_SIZE = 32

SIGNATURE = b"RTM_0101"
MDAT_SIGNATURE = b"RTM_MDAT"

# Spec "Generic FileFormat Data Types": XYZTriplet, three little-endian floats.
XYZTriplet = Struct(
    "x" / Float32l,
    "y" / Float32l,
    "z" / Float32l,
)

# Spec "Transform": a DirectX 4x3 matrix, rows X axis, Y axis, Z axis,
# translation (M11..M43); the fourth column (0, 0, 0, 1) is never stored.
Transform = Struct(
    "Triplet" / Array(4, XYZTriplet) * "rows M1x..M4x; the last is the translation",
)

# Spec "RtmComponent": one bone's pose in one frame.
RtmComponent = Struct(
    "BoneName" / Bytes(NAME_SIZE) * "asciiz, NUL-padded; the header's name at this index",
    "Transform" / Transform,
)

# Spec "RtmFrame": a time and one component per header bone, in header order.
RtmFrame = Struct(
    "FrameTime" / Float32l * "fraction 0.0 .. 1.0 of the whole animation (spec note 4)",
    "Components" / Array(this._.nBones, RtmComponent),
)

# format-facts "The optional RTM_MDAT block": one property (a timed event).
RtmProperty = Struct(
    "Phase" / Float32l * "fraction 0.0 .. 1.0 the property is tied to",
    "Name" / PascalString(Int8ul, "latin-1") * "u8 length, then the bytes, no NUL",
    "Value" / PascalString(Int8ul, "latin-1") * "u8 length, then the bytes, no NUL",
)

# format-facts "The optional RTM_MDAT block": precedes RTM_0101 when present.
RtmMdat = Struct(
    "Signature" / Const(MDAT_SIGNATURE),
    "Reserved" / Int32ul * "always 0 in files seen",
    "nProperties" / Int32ul,
    "Properties" / Array(this.nProperties, RtmProperty),
)


class OptionalBlock(Select):
    """construct's ``Optional(block)`` (``Select(block, Pass)``, which the Kaitai
    export reads as such) for a block that opens with a ``Const``, without its
    guessing: the block is parsed when its signature is there, a fault inside it
    being the block's own, and built whenever one is given, a fault raised.
    ``Optional`` would build a block that fails (a 256-byte name, a count that
    disagrees) as nothing, and the file would lose it without a word."""

    def __init__(self, block: Struct) -> None:
        super().__init__(block, Pass)
        self.block = block
        self.magic: bytes = block.subcons[0].subcon.value

    def _parse(self, stream, context, path):
        at = stream_tell(stream, path)
        head = stream.read(len(self.magic))
        stream_seek(stream, at, 0, path)
        return self.block._parsereport(stream, context, path) if head == self.magic else None

    def _build(self, obj, stream, context, path):
        return None if obj is None else self.block._build(obj, stream, context, path)


# Spec "RtmFile": the whole file; frames extend to its end (no checksum).
RtmFile = Struct(
    "Mdat" / OptionalBlock(RtmMdat) * "properties block, only in some files",
    "Signature" / Const(SIGNATURE) * "not asciiz",
    "Vertex" / XYZTriplet * "displacement of the whole animation per cycle",
    "nFrames" / Int32ul,
    "nBones" / Int32ul,
    "BoneNames" / Array(this.nBones, Bytes(NAME_SIZE)) * "asciiz, 32-byte records",
    "Frames" / Array(this.nFrames, RtmFrame),
    Terminated,
)


# ---------------------------------------------------------------------------
# BMTR: the binarised form the game ships (versions 3, 4 and 5).
#
# Sources: ``format-facts.md`` ("BMTR, the binarised form") and the community
# wiki page "Rtm Binarised File Format"; field names are the wiki's. The LZO1X
# streams carry no length of their own (they end with their end-of-stream
# marker), so finding an array's end takes an LZO1X decoder, which the
# caller hands in (``BmtrPayload``).
# ---------------------------------------------------------------------------

BMTR_SIGNATURE = b"BMTR"

#: Versions seen: 3 (Arma 2, some Arma 3 mods), 4 and 5 (Arma 3).
BMTR_VERSIONS = (3, 4, 5)

#: Before version 5 an array is LZO1X-compressed exactly when its raw data
#: takes this many bytes or more (wiki: "the 1024 byte compression rule").
BMTR_LZO_THRESHOLD = 1024

#: Version 5 flag byte values (wiki: "0 for not compressed, 2 for compressed").
BMTR_RAW = 0
BMTR_LZO = 2



class OneOf(Validator):
    """construct's ``OneOf``, keeping its ``values`` for whoever reports a miss."""

    def __init__(self, subcon: Construct, values: tuple) -> None:
        super().__init__(subcon)
        self.values = values

    def _validate(self, obj, context, path) -> bool:
        return obj in self.values


def bmtr_compressed(version: int, size: int, flag: int | None) -> bool:
    """Whether an array's ``size`` raw bytes are stored as LZO1X: from version
    5 on its ``flag`` says so, before that its size does."""
    return flag == BMTR_LZO if version >= 5 else size >= BMTR_LZO_THRESHOLD


#: Quaternion components are stored as i16 scaled by this (facts note).
BMTR_QUATERNION_SCALE = 16384

#: A NUL-terminated string, as construct's CString, but latin-1 (which CString
#: does not offer), so that every byte reads as one character, as in plain files.
Asciiz = StringEncoded(NullTerminated(GreedyBytes), "latin-1")

# format-facts / wiki "FrameProperty" (v4 and later): a keystone, e.g. a step sound.
BmtrKeystone = Struct(
    "Type" / Int32sl * "0 = step sound, -1 = by name",
    "Name" / Asciiz * "ASCII in every file seen; latin-1 reads any byte",
    "Phase" / Float32l * "fraction 0.0 .. 1.0 the keystone is tied to",
    "Value" / Asciiz,
)

# wiki "RTMB" (v4 and later): the keystones block.
BmtrKeystones = Struct(
    "Zero" / Int32ul * "0 in every file seen",
    "nFrameProperties" / Int32ul,
    "FrameProperties" / Array(this.nFrameProperties, BmtrKeystone),
)

# wiki "RTMB" up to the frame times: header, bone names, keystones.
BmtrHeader = Struct(
    "Type" / Const(BMTR_SIGNATURE),
    "Version" / OneOf(Int32ul, BMTR_VERSIONS) * "3 == Arma 2; 4, 5 == Arma 3",
    "Always1" / Int8ul,
    "Displacement" / XYZTriplet,
    "nFrames" / Int32ul,
    "Generally0" / Int32ul * "0, or 1 in some 2-frame files; meaning unknown",
    "nBones" / Int32ul,
    "NoOfBones" / Int32ul * "same value as nBones; counts BoneNames",
    "BoneNames" / Array(this.NoOfBones, Asciiz) * "NUL-terminated, one after another; ASCII in every file seen",
    "Keystones" / If(this.Version >= 4, BmtrKeystones),
)

# format-facts: one bone's pose relative to its parent, 14 bytes.
BmtrTransform = Struct(
    "Quaternion" / Array(4, Int16sl) * "x y z w, divide by BMTR_QUATERNION_SCALE",
    "Translation" / Array(3, Float16l) * "x y z, half floats",
)


class LzoCodec(Protocol):
    """What parsing and building LZO1X payloads needs (``rtmschema.bmtr.lzo`` is one)."""

    def decompress(self, data: bytes, start: int, size: int, parts: tuple) -> tuple[bytes, int]:
        """The ``size`` bytes the stream at ``data[start:]`` gives, and its length."""

    def compress(self, data: bytes) -> bytes: ...


class BmtrPayload(Construct):
    """The data of a compressed array: ``nElements`` items of ``item`` bytes,
    raw or as an LZO1X stream (which carries no length: it ends with its
    end-of-stream instruction). Parses and builds the raw bytes. The LZO1X work
    comes from outside, as the ``lzo`` parameter (an :class:`LzoCodec`), so that
    this module needs only construct::

        from rtmschema.bmtr import lzo
        tree = BmtrFile.parse(data, lzo=lzo)
    """

    def __init__(self, item: int) -> None:
        super().__init__()
        self.item = item

    def compressed(self, context) -> bool:
        return bmtr_compressed(context._.Version, context.nElements * self.item, context.Compressed)

    @staticmethod
    def codec(context, path) -> LzoCodec:
        codec = context._params.get("lzo")
        if codec is None:
            raise ExplicitError("LZO1X data needs a codec: pass lzo=rtmschema.bmtr.lzo", path=path)
        return codec

    def _parse(self, stream, context, path):
        size = context.nElements * self.item
        if not self.compressed(context):
            return stream_read(stream, size, path)
        start = stream_tell(stream, path)
        rest = stream.read()
        out, used = self.codec(context, path).decompress(rest, 0, size, ())
        stream_seek(stream, start + used, 0, path)
        return out

    def _build(self, obj, stream, context, path):
        data = bytes(obj)
        if self.compressed(context):
            data = self.codec(context, path).compress(data)
        stream_write(stream, data, len(data), path)
        return obj

    def _sizeof(self, context, path):
        raise SizeofError("an LZO1X stream has no size of its own", path=path)


def BmtrArray(item: int) -> Struct:
    """wiki "FrameTimes" / "FramePosition": one compressed array of ``item``-byte items."""
    return Struct(
        "nElements" / Int32ul * "frame times: nFrames; frame transforms: nBones",
        "Compressed" / If(this._.Version >= 5, Int8ul) * "BMTR_RAW or BMTR_LZO",
        "Data" / BmtrPayload(item) * "raw, or LZO1X: by Compressed in v5, by BMTR_LZO_THRESHOLD before",
    )


#: The frame times: f32 each.
BmtrTimes = BmtrArray(4)
#: One frame: a BmtrTransform per bone.
BmtrFrame = BmtrArray(14)

# The whole binarised file: the header, the times, the frames, nothing after.
BmtrFile = Struct(
    *BmtrHeader.subcons,
    "FrameTimes" / BmtrTimes,
    "Frames" / Array(this.nFrames, BmtrFrame),
    Terminated,
)
