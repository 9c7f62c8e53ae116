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

from construct import (
    Array,
    Bytes,
    Const,
    Float32l,
    Int8ul,
    Int32ul,
    Optional,
    PascalString,
    Struct,
    Terminated,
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

# Spec "RtmFile": the whole file; frames extend to its end (no checksum).
RtmFile = Struct(
    "Mdat" / Optional(RtmMdat) * "properties block, only in some files",
    "Signature" / Const(SIGNATURE) * "not asciiz",
    "Vertex" / XYZTriplet * "displacement of the whole animation per cycle",
    "nFrames" / Int32ul,
    "nBones" / Int32ul,
    "BoneNames" / Array(this.nBones, Bytes(NAME_SIZE)) * "asciiz, 32-byte records",
    "Frames" / Array(this.nFrames, RtmFrame),
    Terminated,
)
