# schemas/text.yaml: the text form of an RTM animation, which `rtmschema dump` writes and
# `rtmschema build` reads back into the binary file, byte for byte. The one source for the
# checks `build` (rtmschema.from_text) applies and for docs/text.md; after an edit, run
# `rtmschema docs -o docs/`.
#
# The vocabulary is a subset of JSON Schema, written in YAML:
#   type                  object | array | string | integer, or one of three scalar types of
#                         the text form:
#                           float32      one float32 value (see `$defs.float32` below)
#                           float32-row  `count` float32 values in one string, separated by
#                                        spaces
#                           hex          bytes as hex digits, at most `maxBytes`
#   properties, required, additionalProperties (false, or a schema for every other value),
#   propertyNames (a schema for the keys: `type: integer` reads keys such as 3 or "3"),
#   items, minItems, maxItems, const, enum, minimum, maximum, pattern, description, $ref
#   ("#/$defs/NAME"). Ours: `encoding` with `maxBytes` (the string's size in that encoding),
#   `count` (values in a float32-row).
# Rules the vocabulary cannot state are listed under `constraints` and checked by
# rtmschema.text. Every fault is reported as `line N, KEY: what`, KEY a data path such as
# frames[3].transforms[7].
$schema: rtmschema text form schema (JSON Schema subset, see the header of this file)
title: RTM animation, text form
version: 1
description: |
  One document (YAML, or JSON with the same keys) per animation: the header fields, the
  optional RTM_MDAT block of properties, the bone names, and per frame its time and one row
  of 12 matrix values per bone. Floats are written so that they read back bit for bit, and
  the raw 32-byte name fields appear only where they are not the name padded with zero
  bytes, so that `rtmschema build` gives back the very bytes `rtmschema dump` read. Edit
  any value by hand and build: the file carries the edit.
type: object
required: [rtm_text, format, displacement, bones, frames]
additionalProperties: false
properties:
  rtm_text:
    description: Version of the text form. Always 1.
    type: integer
    const: 1
  format:
    description: >-
      The source file's format: RTM_0101 for a plain file (with or without an RTM_MDAT
      block), BMTR for a binarised one. `build` writes a file of this format: a BMTR text is
      binarised again (at its `version`, through `--skeleton`), within the quantisation.
    type: string
    enum: [RTM_0101, BMTR]
  version:
    description: >-
      The BMTR version of a binarised source, which `build` writes again; absent for plain
      files. The versions here are those the BMTR writer can write (`rtmschema.grammar.BMTR_VERSIONS`).
    type: integer
    enum: [3, 4, 5]
  n_frames:
    description: >-
      The header's nFrames, for reading; optional. When present it must equal the number of
      `frames`.
    type: integer
    minimum: 0
    maximum: 4294967295
  n_bones:
    description: >-
      The header's nBones, for reading; optional. When present it must equal the number of
      `bones`.
    type: integer
    minimum: 0
    maximum: 4294967295
  displacement:
    description: >-
      The header's Vertex: the movement x y z of the whole animation per cycle, e.g.
      `0.0 0.0 -1.62` for a rifle walk step.
    type: float32-row
    count: 3
  mdat:
    description: >-
      The RTM_MDAT block in front of RTM_0101, present exactly when the file has one (also
      a block of no properties). Without it the file starts with RTM_0101.
    type: object
    required: [reserved, properties]
    additionalProperties: false
    properties:
      reserved:
        description: The u32 after the signature; 0 in every file seen.
        type: integer
        minimum: 0
        maximum: 4294967295
      properties:
        description: The timed events (e.g. foot-step sounds), in file order.
        type: array
        items:
          type: object
          required: [phase, name, value]
          additionalProperties: false
          properties:
            phase:
              description: Fraction 0..1 of the animation the property is tied to.
              $ref: "#/$defs/float32"
            name:
              description: The property's name, e.g. StepSound.
              $ref: "#/$defs/short_text"
            value:
              description: Its value, often empty.
              $ref: "#/$defs/short_text"
  bones:
    description: The header's bone names, in file order; frames hold one row per bone, in this order.
    type: array
    items:
      $ref: "#/$defs/bone_name"
  raw_names:
    description: >-
      The header's raw name fields that are not the bone name padded with zero bytes
      (junk after the NUL, common in real files), by bone index. Each must spell its bone
      name up to the first zero byte.
    $ref: "#/$defs/raw_names"
  frames:
    description: The frames, in file order.
    type: array
    items:
      type: object
      required: [time, transforms]
      additionalProperties: false
      properties:
        time:
          description: >-
            FrameTime: the fraction 0..1 of the whole animation at which this frame is
            shown (real files also use other conventions).
          $ref: "#/$defs/float32"
        raw_names:
          description: >-
            This frame's raw component name fields (RtmComponent.BoneName) that are not the
            header's bone name padded with zero bytes, by bone index.
          $ref: "#/$defs/raw_names"
        transforms:
          description: >-
            One row per bone, in the order of `bones`: the 4x3 matrix M11 M12 M13  M21 M22
            M23  M31 M32 M33  M41 M42 M43, rows X axis, Y axis, Z axis, translation (row
            vectors; the game's axes are Y up).
          type: array
          items:
            type: float32-row
            count: 12
constraints:
  - Every frame has as many `transforms` rows as there are `bones`.
  - "`raw_names` keys are bone indices: 0 <= index < number of `bones`."
  - A header `raw_names` field spells its bone name up to the first zero byte.
  - "`n_frames` and `n_bones`, when present, equal the number of `frames` and `bones`."
  - "`version` is given only with `format: BMTR`."
$defs:
  float32:
    description: >-
      One float32 value: a decimal (the shortest that reads back to the same float32, e.g.
      0.1, -0.0, 1.0e-05; any decimal is accepted and rounded to the nearest float32),
      .inf or -.inf (also inf, -inf), or a NaN as its 32-bit pattern, nan:0x7fc00000 (sign
      and payload kept; a bare nan or .nan is 0x7fc00000). In JSON, a number or a string.
    type: float32
  short_text:
    description: Text of at most 255 bytes in ISO 8859-1 (a u8 length, then the bytes).
    type: string
    encoding: latin-1
    maxBytes: 255
  bone_name:
    description: >-
      A bone name: at most 32 bytes in ISO 8859-1, no NUL. The game matches bone names
      case-insensitively.
    type: string
    encoding: latin-1
    maxBytes: 32
    pattern: '^[^\x00]*$'
  raw_names:
    description: >-
      Raw 32-byte name fields by bone index, as hex digits; trailing zero bytes may be left
      out (they are written back as zeros). E.g. 5370696e65000074745061636b is
      `Spine\0\0ttPack` and 19 zero bytes.
    type: object
    propertyNames:
      type: integer
      minimum: 0
    additionalProperties:
      type: hex
      maxBytes: 32
