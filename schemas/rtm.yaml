# schemas/rtm.yaml: the plain RTM animation format (RTM_0101, with the optional RTM_MDAT
# block) and the rules `rtmschema check` applies to it. The one source for the layout docs
# (docs/format.md), the rule docs (docs/rules.md), the checker's rule metadata and the fuzzer's
# value domains. Regenerate the docs with `rtmschema docs -o docs/` after any edit.
#
# 1. The layout, in Kaitai Struct's vocabulary: `meta`, `doc`, `doc-ref`, `seq`, `instances`,
#    `types`; per field `id` (the spec's name in snake_case), `type`, `size`, `contents`,
#    `encoding`, `if`, `repeat`/`repeat-expr`, `valid`, `doc`, `doc-ref`.
#    - `doc-ref` is a section heading of the spec (../shared/spec/rtm-format.txt), e.g.
#      `RtmFrame`, or `format-facts.md: <heading>` for a section of the facts note.
#    - `valid` is the domain a conforming file keeps to. Only `contents` (the signatures) makes
#      rtmschema's reader fail; every other value outside `valid` is decoded, and the checker
#      reports it under the rules the field's `-rules` lists.
#    Keys of ours start with "-" (Kaitai's form for extension keys, which its compiler skips):
#    - `-grammar`: the construct field of rtmschema/grammar.py this field is (on a type: the
#      construct struct). `Name.length` is the u8 length prefix of the PascalString `Name`.
#      tests/test_schema_drift.py fails on any disagreement in names, order, sizes, counts.
#    - `-terminated` (root): the data must end right after the last field (grammar
#      `Terminated`).
#    - `-rules`: the checker rules that report values of this field outside `valid`.
#    - `-domain`: what Kaitai cannot say, for generators (the fuzzer) and readers:
#        range: [lo, hi]     realistic values (counts, floats) a valid generated file draws from
#        length: [lo, hi]    string length in bytes, without the NUL
#        charset: ascii-name printable ASCII, no space
#        floats: {inside: [...], outside: [...]}  IEEE classes a rule-clean file may hold
#                (inside) and those the `-rules` report (outside). Classes: zero, -0.0,
#                subnormal, huge (|x| near 3.4e38), nan, inf, -inf.
#        doc: why
#
# 2. `rules`: every check rule with `code` (stable: never reused, new rules get new codes),
#    `slug`, default `severity` (error | warning | info), one-line `summary`, `doc` (what, why
#    it matters in the game and tools, how to fix), `path` (the data path pattern findings
#    carry; `[*]` is any index, `|` separates alternatives, `*` alone is any path),
#    `parameters` (name: {default, doc}), `examples: {pass, fail}` and `explains` (code
#    prefixes of the rules whose findings in the same file a finding of this one explains: a
#    report lists it and counts those without listing them). A rule that
#    `rtmschema check --fix` can mend also has `fix` (`safe`: what the game plays stays the
#    same; `unsafe`: it may change, so the fix runs only with `--unsafe-fixes`), `fix-doc`
#    (what the fix does, and why it is that safe) and `fixed` (what the fix alone makes of
#    the fail example, in the example language below; a test holds the fix to it).
#    tests/test_fixes.py fails unless the rules with `fix` are exactly those with a fix in
#    rtmschema/checks/fixes/.
#
# The example language. An example is a mapping of overrides on a default clean animation:
# bones [Pelvis, Spine, Spine1], 3 frames at times 0, 0.5, 1, identity transforms, zero
# displacement, no properties. `rtmschema.schema.build_example(example)` turns it into bytes
# with rtmschema's own writer. Keys, applied in this order:
#   bones: [name, ...]              the header's bone names (each frame's names follow them;
#                                   a 32-character name fills its field with no NUL); a new
#                                   count gives every frame identity transforms
#   times: [t, ...]                 the frame times; their count is the frame count
#   transforms: [{frame: f, bone: b, matrix: [[x, y, z] x 4]}]
#                                   one component's matrix: rows X axis, Y axis, Z axis,
#                                   translation (the spec's M11..M43)
#   displacement: [x, y, z]         the spec's Vertex
#   properties: [[phase, name, value], ...]   written as an RTM_MDAT block
#   frame_names: [{frame: f, bone: b, name: s}]   one frame's component name, unlike the header
#   name_bytes: [{frame: header | f, bone: b, hex: "..."}]
#                                   a raw 32-byte name field (the header's or frame f's): hex
#                                   gives its first bytes, the rest is zero
#   raw: {signature: "...", truncate: N, append_hex: "...", append_zeros: N}
#                                   byte damage after writing, in this order: overwrite the
#                                   first 8 bytes, keep only the first N bytes, append bytes
#   skeleton: [[bone, parent], ...] not part of the bytes: the skeleton the checker is given
#                                   (parent "" for a root)
#   expect: {path: P, also: [{code, path}, ...]}   fail examples only: the rule reports P; the
#                                   findings on these bytes are exactly that plus `also`
# A pass example gives no finding at all. Floats are numbers or "nan", "inf", "-inf", "-0.0".

meta:
  id: rtm
  title: RTM skeletal animation, plain (RTM_0101) with the optional RTM_MDAT block
  application: Operation Flashpoint, Arma (Bohemia Interactive)
  file-extension: rtm
  license: MIT
  endian: le
doc: |
  A skeletal animation: a list of bone names, then frames, each a time (a fraction of the
  whole animation) and one 4x3 matrix per bone, the bone's pose relative to the model's rest
  pose. Some files start with an RTM_MDAT block of timed properties (e.g. foot-step sounds).
  There is no checksum and no end marker: the frames extend to the end of the file. The
  binarised form (BMTR, what the game ships) is another format.
doc-ref:
  - RtmFile
  - "format-facts.md: The optional RTM_MDAT block (properties)"
  - "format-facts.md: Files are what their bytes say"
-grammar: RtmFile
-terminated: true
seq:
  - id: mdat
    -grammar: Mdat
    type: rtm_mdat
    if: magic == "RTM_MDAT"
    doc: The properties block; writers emit it only when there is at least one property.
    doc-ref: "format-facts.md: The optional RTM_MDAT block (properties)"
  - id: signature
    -grammar: Signature
    contents: RTM_0101
    doc: The format's signature; not NUL-terminated.
    doc-ref: RtmFile
    -rules: [RTM001]
  - id: vertex
    -grammar: Vertex
    type: xyz_triplet
    doc: >-
      Displacement of the whole animation per cycle (the spec's "total moving"; the checker
      calls it `displacement`), e.g. (0, 0, -1.62) for a rifle walk step; 0 for animations in
      place. -0.0 occurs and is kept.
    doc-ref: ["RtmFile", "format-facts.md: Displacement (the spec's `Vertex`)"]
    -rules: [RTM306]
    -domain:
      range: [-5.0, 5.0]
      floats: {inside: [zero, "-0.0"], outside: [nan, inf, -inf]}
      doc: Real files move up to 5 m per cycle (a dog's jump); most stand still.
  - id: n_frames
    -grammar: nFrames
    type: u4
    valid: {min: 1}
    doc: Number of frames.
    doc-ref: RtmFile
    -rules: [RTM208]
    -domain:
      range: [0, 5000]
      doc: Real files hold 1 to a few hundred frames (351 the most in the corpus).
  - id: n_bones
    -grammar: nBones
    type: u4
    valid: {min: 1}
    doc: Number of bones, the same in every frame.
    doc-ref: RtmFile
    -rules: [RTM209]
    -domain:
      range: [0, 256]
      doc: 25 bones in OFP, 65 in Arma's character; the corpus has 4 to 171.
  - id: bone_names
    -grammar: BoneNames
    type: strz
    size: 32
    encoding: ISO-8859-1
    repeat: expr
    repeat-expr: n_bones
    valid: {expr: "_.length >= 1 and _.length <= 31"}
    doc: >-
      The bones, in the order every frame repeats them. 32-byte fields: the name, a NUL, then
      padding; in most real files the padding holds junk (leftovers of older names), which
      rtmschema keeps for byte-exact output. The game matches names ignoring case.
    doc-ref: ["BoneNames", "format-facts.md: Bone names"]
    -rules: [RTM203, RTM204, RTM205, RTM206, RTM207]
    -domain:
      length: [1, 31]
      charset: ascii-name
      doc: Real names are ASCII, at most 21 characters, CamelCase (Pelvis, LeftHandThumb1).
  - id: frames
    -grammar: Frames
    type: rtm_frame
    repeat: expr
    repeat-expr: n_frames
    doc: The frames, in time order.
    doc-ref: ["RtmFile", "RtmFrame"]
    -rules: [RTM002, RTM003]
instances:
  magic:
    pos: 0
    size: 8
    type: str
    encoding: ASCII
    doc: The first 8 bytes, `RTM_MDAT` or `RTM_0101`; tells whether the mdat block is there.
    doc-ref: "format-facts.md: Files are what their bytes say"
types:
  rtm_frame:
    -grammar: RtmFrame
    doc: A time and one component per bone, in header order.
    doc-ref: RtmFrame
    seq:
      - id: frame_time
        -grammar: FrameTime
        type: f4
        valid: {expr: "_ >= 0.0 and _ <= 1.0"}
        doc: >-
          When this frame shows, as a fraction of the whole animation (the duration comes from
          the game's config): ten evenly spaced frames are 0, 0.1, ... 0.9 or up to 1.0. Times
          never decrease. The spec's convention is first 0, last 1; real files also use
          (i+1)/n, (i+1)/(n+1) and others.
        doc-ref: ["RtmFrame", "Note4 Frametime", "format-facts.md: Frame times"]
        -rules: [RTM101, RTM102, RTM103, RTM104, RTM105]
        -domain:
          range: [0.0, 1.0]
          floats: {inside: [zero, "-0.0", subnormal], outside: [nan, inf, -inf, huge]}
          doc: Non-decreasing, without duplicates, in every real file seen.
      - id: components
        -grammar: Components
        type: rtm_component
        repeat: expr
        repeat-expr: _parent.n_bones
        doc: One per header bone, in header order.
        doc-ref: RtmComponent
  rtm_component:
    -grammar: RtmComponent
    doc: One bone's pose in one frame.
    doc-ref: RtmComponent
    seq:
      - id: bone_name
        -grammar: BoneName
        type: strz
        size: 32
        encoding: ISO-8859-1
        doc: >-
          The header's name at this index, again (redundant); its padding junk differs from
          the header copy's.
        doc-ref: ["RtmComponent", "format-facts.md: Bone names"]
        -rules: [RTM201, RTM202, RTM206]
        -domain:
          length: [1, 31]
          charset: ascii-name
          doc: Equal to bone_names at the same index.
      - id: transform
        -grammar: Transform
        type: transform
        doc: The bone's pose.
        doc-ref: Transform
  transform:
    -grammar: Transform
    doc: >-
      A DirectX 4x3 matrix in row-vector convention: rows X axis, Y axis, Z axis, translation
      (M11..M43); the fourth column (0, 0, 0, 1) is not stored. The pose is relative to the
      model's rest pose (identity = rest pose), not to the parent bone. The axes should be
      orthogonal; a uniform scale is allowed; real exports show small skew.
    doc-ref: ["Transform", "format-facts.md: Transforms"]
    seq:
      - id: triplet
        -grammar: Triplet
        type: xyz_triplet
        repeat: expr
        repeat-expr: 4
        doc: Rows M1x, M2x, M3x (the axes), then M4x (the translation, in metres; Y up).
        -rules: [RTM301, RTM302, RTM303, RTM304]
        -domain:
          range: [-2.0, 2.0]
          floats: {inside: [zero, "-0.0", subnormal], outside: [nan, inf, -inf]}
          doc: >-
            Axis values lie in [-1, 1] (rotations); translations of real bones stay within
            2 m, though one broken export has 45..125 m.
  xyz_triplet:
    -grammar: XYZTriplet
    doc: Three floats.
    doc-ref: Conventions
    seq:
      - id: x
        -grammar: x
        type: f4
        valid: {expr: "_ - _ == 0.0"}
        doc: Finite (NaN and infinities make `_ - _` NaN).
        -rules: [RTM301, RTM306]
      - id: y
        -grammar: y
        type: f4
        valid: {expr: "_ - _ == 0.0"}
        doc: Finite.
        -rules: [RTM301, RTM306]
      - id: z
        -grammar: z
        type: f4
        valid: {expr: "_ - _ == 0.0"}
        doc: Finite.
        -rules: [RTM301, RTM306]
  rtm_mdat:
    -grammar: RtmMdat
    doc: The properties block; the RTM_0101 data follows right after it.
    doc-ref: "format-facts.md: The optional RTM_MDAT block (properties)"
    seq:
      - id: signature
        -grammar: Signature
        contents: RTM_MDAT
        doc: The block's signature.
        -rules: [RTM001]
      - id: reserved
        -grammar: Reserved
        type: u4
        valid: {eq: 0}
        doc: Always 0 in the files seen; meaning unknown. rtmschema keeps what it reads.
      - id: n_properties
        -grammar: nProperties
        type: u4
        doc: Number of properties.
        -domain:
          range: [0, 16]
          doc: Writers emit the block only with at least one property; readers accept 0.
      - id: properties
        -grammar: Properties
        type: rtm_property
        repeat: expr
        repeat-expr: n_properties
        doc: The properties, in file order.
  rtm_property:
    -grammar: RtmProperty
    doc: One timed property (an event), e.g. name `StepSound` with an empty value.
    doc-ref: "format-facts.md: The optional RTM_MDAT block (properties)"
    seq:
      - id: phase
        -grammar: Phase
        type: f4
        valid: {expr: "_ >= 0.0 and _ <= 1.0"}
        doc: The point of the animation (a fraction, like frame_time) the property is tied to.
        -rules: [RTM501]
        -domain:
          range: [0.0, 1.0]
          floats: {inside: [zero, "-0.0"], outside: [nan, inf, -inf, huge]}
      - id: len_name
        -grammar: Name.length
        type: u1
        valid: {min: 1}
        doc: Length of name in bytes.
        -rules: [RTM502]
      - id: name
        -grammar: Name
        type: str
        size: len_name
        encoding: ISO-8859-1
        doc: The property's name, no NUL.
        -domain:
          length: [1, 32]
          charset: ascii-name
          doc: Typically `StepSound`.
      - id: len_value
        -grammar: Value.length
        type: u1
        doc: Length of value in bytes.
      - id: value
        -grammar: Value
        type: str
        size: len_value
        encoding: ISO-8859-1
        doc: The property's value, no NUL; often empty.
        -domain:
          length: [0, 32]

rules:
  # --- 0xx: the bytes -------------------------------------------------------------------
  - code: RTM001
    slug: signature
    severity: error
    summary: The file starts with neither `RTM_0101` nor `RTM_MDAT`.
    path: header.Signature
    doc: >-
      Every plain RTM file starts with the 8 bytes `RTM_0101`, or with `RTM_MDAT` when a
      properties block comes first; a binarised one starts with `BMTR` (schemas/bmtr.yaml,
      rules RTM6xx). Anything else is not an animation the game or the tools can load:
      often a file saved by another program under an `.rtm` name, a text file, or a file
      damaged at its start. Nothing else is checked. Re-export the animation, or check that
      the file is what its name says (detect formats by their first bytes, not by the name).
    examples:
      pass: {}
      fail:
        raw: {signature: RTM_0102}
        expect: {path: header.Signature}
  - code: RTM002
    slug: truncated
    severity: error
    summary: The data ends inside a declared field.
    path: "*"
    doc: >-
      The header declares how many bones and frames follow, and the data ran out before
      them; the finding gives the offset where it ran out and the field it was reading (a
      frame time, a component's name or matrix, a property string). The game refuses or
      misreads such a file. Usually an interrupted copy or download, or a writer that crashed:
      take the file again from its source. The frames before the fault are still checked;
      RTM105 and RTM208 are not reported on a truncated file (its end is missing, not
      mistimed). A count the data does not bear out also misplaces what is read by it: a
      lying nBones reads frame data as hundreds of empty bone names. So a report lists this
      finding and counts, but does not list, the file's name, time, matrix and skeleton
      findings (`rtmschema check --show-explained` lists them).
    explains: [RTM1, RTM2, RTM3, RTM4]
    examples:
      pass: {}
      fail:
        raw: {truncate: 370}
        expect: {path: "frames[1].time"}
  - code: RTM003
    slug: trailing-bytes
    severity: error
    summary: Bytes after the last declared frame.
    path: "frames[*]"
    doc: >-
      The format has no end marker: the frame count in the header says where the data ends,
      and here more bytes follow (the finding says how many, and whether they make whole
      frames: "header says 10 frames, the file holds 12"). Readers that trust the count
      ignore the extra frames, so the animation plays shorter than its author meant; strict
      readers refuse it. Fix the frame count, or cut the extra bytes, by re-exporting.
    examples:
      pass: {}
      fail:
        raw: {append_hex: "00000000"}
        expect: {path: "frames[3]"}
  # --- 1xx: frame times -----------------------------------------------------------------
  - code: RTM101
    slug: time-order
    severity: error
    summary: A frame time lower than the one before.
    path: "frames[*].time"
    doc: >-
      Frame times are fractions of the whole animation and must never decrease: the engine
      interpolates between neighbouring frames by time, so a step back plays the frames out
      of order or makes the pose jump. Reported at each frame whose time is lower than the
      previous frame's (non-finite times are RTM104's and are not compared). Usually frames
      re-ordered or merged by hand: sort the frames, or re-export.
    fix: unsafe
    fix-doc: >-
      Sorts the frames by time, stable (frames of equal time keep their order), each
      frame moving whole: its time, its matrices and its raw name fields. Frames with a
      non-finite time (RTM104's) keep their places. Unsafe: it changes the order the frames
      play in, and the order may be right and a time wrong.
    examples:
      pass:
        times: [0, 0.25, 0.5, 1]
      fail:
        times: [0, 0.5, 0.4, 1]
        expect: {path: "frames[2].time"}
    fixed: {times: [0, 0.4, 0.5, 1]}
  - code: RTM102
    slug: time-duplicate
    severity: warning
    summary: A frame time equal to the one before.
    path: "frames[*].time"
    doc: >-
      Two frames at the same time: the engine can show only one of them, so the other is
      dead weight, and if their poses differ the animation snaps. No real file seen has
      duplicates (a static pose is two frames at 0 and 1). Reported at the second of the
      pair. Delete one of the frames, or spread the times.
    fix: unsafe
    fix-doc: >-
      Removes the reported frame (the second of each pair of equal times), whole.
      Unsafe: when the two poses differ, the one the game showed may be the one removed.
    examples:
      pass:
        times: [0, 0.5, 1]
      fail:
        times: [0, 0.5, 0.5, 1]
        expect: {path: "frames[2].time"}
    fixed: {}
  - code: RTM103
    slug: time-range
    severity: warning
    summary: A frame time outside [0, 1].
    path: "frames[*].time"
    doc: >-
      Times are fractions of the whole animation, 0 to 1 (spec note 4); the length in seconds
      comes from the game's config. A time outside is either a raw frame number or seconds
      (one real file has 0.5..13.5) or a broken export; the engine clamps or skips such
      frames, so part of the animation never plays. Rescale the times into [0, 1].
    fix: unsafe
    fix-doc: >-
      Rescales the finite times linearly so that the lowest becomes 0 and the highest 1
      (the same fix as RTM105's); not when all finite times are equal. Unsafe: it changes when
      every frame plays, and whether the times were frames, seconds or a broken export is a
      guess.
    examples:
      pass:
        times: [0, 0.5, 1]
      fail:
        times: [0, 0.5, 1.5]
        expect:
          path: "frames[2].time"
          also: [{code: RTM105, path: "frames[2].time"}]
    fixed: {times: [0, 0.33333334, 1]}
  - code: RTM104
    slug: time-nonfinite
    severity: error
    summary: A NaN or infinite frame time.
    path: "frames[*].time"
    doc: >-
      A frame time that is not a number (NaN) or infinite cannot be placed on the timeline:
      interpolation with it yields NaN poses, which the game shows as a vanished or exploded
      model. It comes from a division by zero in an exporter (e.g. a one-frame animation
      timed i/(n-1)). Give the frame a real time.
    examples:
      pass:
        times: [0, 0.5, 1]
      fail:
        times: [0, "nan", 1]
        expect: {path: "frames[1].time"}
  - code: RTM105
    slug: time-bounds
    severity: info
    summary: The first time is not 0 or the last is not 1.
    path: "frames[*].time"
    doc: >-
      The spec's convention runs the times from 0 to 1, so the first frame shows at the
      start and the last at the end. Real files also use (i+1)/n, (i+1)/(n+1) or a single
      frame at 0.5, and the game plays them, but the animation then starts or ends between
      poses, which can show as a small hitch when it loops. Reported at the first frame,
      the last, or both; not on a file without frames or a truncated one. Informational:
      change only if the animation visibly hitches.
    fix: unsafe
    fix-doc: >-
      Rescales the finite times linearly so that the lowest becomes 0 and the highest 1
      (the same fix as RTM103's); not when all finite times are equal (a single frame).
      Unsafe: the game plays the file as it is, and the fix changes when every frame plays.
    examples:
      pass:
        times: [0, 0.5, 1]
      fail:
        times: [0.25, 0.5, 1]
        expect: {path: "frames[0].time"}
    fixed: {times: [0, 0.33333334, 1]}
  # --- 2xx: bones and names ---------------------------------------------------------------
  - code: RTM201
    slug: component-name
    severity: error
    summary: A frame's component name differs from the header's name at that index.
    path: "frames[*].components[*].name"
    doc: >-
      Each frame repeats the header's bone names in the same order. The game takes the
      header's list, so a component with another name means the frame's matrices may belong
      to other bones than the header says: a sign of frames spliced from another animation
      or a broken writer. No real file shows it. Names that differ only in letter case are
      RTM202's, not this rule's. Re-export, or rewrite the frames with the header's names.
    fix: unsafe
    fix-doc: >-
      Writes the header's name into the reported frames' name fields: the name and its NUL,
      zeros up to the end of the old name; the padding after it stays. Unsafe: the game
      reads the header's names, so it plays the same, but the frame's own name may be the
      true one (frames spliced from another animation), and the fix erases that sign.
    examples:
      pass: {}
      fail:
        frame_names: [{frame: 1, bone: 2, name: Spine2}]
        expect: {path: "frames[1].components[2].name"}
    fixed: {}
  - code: RTM202
    slug: component-name-case
    severity: warning
    summary: A frame's component name differs from the header's only in letter case.
    path: "frames[*].components[*].name"
    doc: >-
      As RTM201, but the names are equal ignoring case. The game ignores case, so it plays
      correctly; tools that compare names exactly (some editors and converters) treat the
      bone as missing. Rewrite the frame's name with the header's spelling.
    fix: safe
    fix-doc: >-
      Writes the header's spelling into the reported frames' name fields (the same bytes
      ignoring case, so the padding stays where it is). Safe: the game ignores case and reads
      the header's names anyway.
    examples:
      pass: {}
      fail:
        frame_names: [{frame: 1, bone: 1, name: spine}]
        expect: {path: "frames[1].components[1].name"}
    fixed: {}
  - code: RTM203
    slug: bone-duplicate
    severity: error
    summary: Two header names equal ignoring case.
    path: "bones[*]"
    doc: >-
      The game finds a bone's track by name, ignoring case, so of two tracks named alike
      only one ever plays and the other bone's motion is lost (or the two fight, depending
      on the tool). Reported at the later name. Rename or remove one of the bones.
    examples:
      pass: {}
      fail:
        bones: [Pelvis, Spine, spine]
        expect: {path: "bones[2]"}
  - code: RTM204
    slug: bone-name-empty
    severity: error
    summary: An empty header name.
    path: "bones[*]"
    doc: >-
      A bone name field that starts with NUL names no bone: the game cannot bind its track to
      any bone of the model, and tools that key tracks by name lose it or clash with other
      empty names. Usually a writer that lost a name. Name the bone, or remove its track.
    examples:
      pass: {}
      fail:
        bones: [Pelvis, "", Spine1]
        expect: {path: "bones[1]"}
  - code: RTM205
    slug: bone-name-unterminated
    severity: warning
    summary: A 32-byte header name field with no NUL.
    path: "bones[*]"
    doc: >-
      Names are NUL-terminated in their 32-byte fields, so at most 31 characters fit. A field
      without a NUL holds a 32-character name that readers may cut at 31, run past, or reject,
      so the bone matches no model bone in some tools. Reported on header fields (a frame's
      field that differs from the header is RTM201's). Shorten the bone's name to at most 31
      characters, in the model and in the animation.
    examples:
      pass: {}
      fail:
        bones: [Pelvis, Spine, RightHandMiddle1_IK_helper_bone_]
        expect: {path: "bones[2]"}
  - code: RTM206
    slug: bone-name-padding
    severity: info
    summary: Non-zero bytes after the terminating NUL of a name field.
    path: "bones[*] | frames[*].components[*].name"
    doc: >-
      The bytes after a name's NUL are padding, and most real files fill them with junk
      (leftovers of older, longer names and stack garbage). Readers ignore them and
      rtmschema keeps them for byte-exact output, so this is harmless; it shows that the
      writer does not clear its buffers and can leak data from the author's machine. One
      finding per bone, at its first field with junk (the header first, then the frames),
      counting the bone's fields that have it. To clear it, load and write the animation
      with a writer that pads with zeros.
    fix: safe
    fix-doc: >-
      Zeros the bytes after the NUL in every name field of the reported bones (the header's
      and each frame's); the names stay. Safe: readers ignore the padding.
    examples:
      pass: {}
      fail:
        name_bytes: [{frame: header, bone: 0, hex: 50656c7669730074745061636b}]
        expect: {path: "bones[0]"}
    fixed: {}
  - code: RTM207
    slug: bone-name-charset
    severity: warning
    summary: A header name with non-ASCII or control characters.
    path: "bones[*]"
    doc: >-
      Bone names match the model's selection names, which are plain ASCII. A byte outside
      printable ASCII (an accented letter in the author's code page, a tab, a stray control
      byte) decodes differently between tools, and the bone then matches nothing. Real names
      are ASCII only. Rename the bone with ASCII letters, digits and underscores.
    examples:
      pass: {}
      fail:
        bones: [Pelvis, "Spïne", Spine1]
        expect: {path: "bones[1]"}
  - code: RTM208
    slug: no-frames
    severity: warning
    summary: nFrames is 0.
    path: header.nFrames
    doc: >-
      An animation without frames has no pose to show; the game plays nothing, or the rest
      pose, and some tools fail to interpolate. Usually an export with an empty time range.
      Not reported on a truncated file. Export at least one frame (a static pose is usually
      two identical frames at 0 and 1).
    examples:
      pass:
        times: [0, 1]
      fail:
        times: []
        expect: {path: header.nFrames}
  - code: RTM209
    slug: no-bones
    severity: warning
    summary: nBones is 0.
    path: header.nBones
    doc: >-
      An animation that animates no bone does nothing in the game. Usually an export from a
      scene whose skeleton was not selected, or with a name filter that matched no bone.
      Export again with the skeleton's bones selected.
    examples:
      pass: {}
      fail:
        bones: []
        expect: {path: header.nBones}
  # --- 3xx: transforms --------------------------------------------------------------------
  - code: RTM301
    slug: transform-nonfinite
    severity: error
    summary: A NaN or infinite value in a component's matrix.
    path: "frames[*].components[*].transform"
    doc: >-
      A NaN or infinite matrix value makes the bone's pose undefined: the game draws the bone
      (and the mesh skinned to it) stretched to infinity or not at all. It comes from
      degenerate math in an exporter (normalising a zero vector). Such matrices are not
      checked further (RTM302..RTM304). Re-export, or replace the frame's matrix with a
      neighbouring frame's.
    examples:
      pass: {}
      fail:
        transforms:
          - {frame: 1, bone: 2, matrix: [[1, 0, 0], [0, "nan", 0], [0, 0, 1], [0, 0, 0]]}
        expect: {path: "frames[1].components[2].transform"}
  - code: RTM302
    slug: transform-skew
    severity: warning
    summary: The matrix's axes are not orthogonal beyond a tolerance.
    path: "frames[*].components[*].transform"
    parameters:
      tolerance:
        default: 0.05
        doc: >-
          The largest |cos| allowed between two of the three axes (each normalised); 0.05
          is 87.1 degrees. Measured on the 22 plain corpus files (68,194 matrices;
          tools/corpus_transform_stats.py): the
          largest |cos| is 0.0151 (SOCOMD PH_HighReady), 99.9% are below 0.0109, 236
          matrices exceed 0.01 and 1 exceeds 0.015; the facts note reports up to 0.015
          over a few hundred more files. 0.05, over 3 times the worst real export, keeps all
          of them quiet; a clearly sheared matrix (|cos| 0.2, 78.5 degrees) warns.
    doc: >-
      A bone's rotation should have orthogonal axes. Real exports carry a little skew on arm
      and leg bones, which the engine shows as a slightly sheared mesh; beyond the tolerance
      the mesh visibly shears, a sign of a broken matrix (interpolated element-wise, or
      rows and columns mixed up). Axes of zero length are RTM303's and are not compared.
      Re-orthonormalise the matrix (e.g. by a polar decomposition) or re-export.
    fix: unsafe
    fix-doc: >-
      Replaces the rotation part of each reported matrix by the nearest rotation (the
      orthogonal factor of its polar decomposition, by SVD) with each axis scaled back to its
      old length, so a scale (RTM303's) stays; the translation stays. Not for a mirror
      (RTM304's) or a degenerate matrix. Unsafe: the bone's pose changes; the shear may have
      been the only sign of a matrix broken in another way.
    examples:
      pass:
        transforms:
          - {frame: 1, bone: 2, matrix: [[1, 0, 0], [0.015, 0.9998875, 0], [0, 0, 1], [0, 0, 0]]}
      fail:
        transforms:
          - {frame: 1, bone: 2, matrix: [[1, 0, 0], [0.2, 0.9797959, 0], [0, 0, 1], [0, 0, 0]]}
        expect: {path: "frames[1].components[2].transform"}
    fixed: {transforms: [{frame: 1, bone: 2, matrix: [[0.99493617, -0.10050897, 0], [0.10050897, 0.9949361, 0], [0, 0, 1], [0, 0, 0]]}]}
  - code: RTM303
    slug: transform-scale
    severity: info
    summary: An axis length differs from 1 beyond a tolerance.
    path: "frames[*].components[*].transform"
    parameters:
      tolerance:
        default: 0.02
        doc: >-
          The largest | |axis| - 1 | allowed. Measured on the 22 plain corpus files (68,194
          matrices; tools/corpus_transform_stats.py): axis lengths 0.9948..1.0070, so export noise stays within 0.007 (490
          matrices exceed 0.005, none 0.007); the facts note gives 0.995..1.007 over a few
          hundred files. Deliberate scale seen in real files is 0.904 to 1.1475 (arm-roll
          bones, a finger), off by 0.096 or more. 0.02 is about 3 times the noise and well
          below deliberate scale, so noise stays quiet and real scale shows.
    doc: >-
      The engine allows scaled bones (real files scale arm-roll bones by 0.904 or 1.108 and
      a finger by 1.1475 to fix skinning), so this is informational: it lists the bones an
      animation scales, which is easy to miss and grows or shrinks the mesh around them.
      A length far from 1 or 0 shows a broken matrix. If the scale is not meant, remove it
      from the rig before exporting.
    fix: unsafe
    fix-doc: >-
      Divides each axis of the reported matrices by its length, so the rotation part has unit
      axes (for axes at right angles, this is the nearest rotation); the angles between the
      axes (RTM302's) and the translation stay. Not for an axis of length 0 or a non-finite
      one. Unsafe: real files scale bones on purpose (arm-roll bones, a finger), and the
      fix removes that scale from the mesh.
    examples:
      pass:
        transforms:
          - {frame: 1, bone: 2, matrix: [[1.007, 0, 0], [0, 0.995, 0], [0, 0, 1], [0, 0, 0]]}
      fail:
        transforms:
          - {frame: 1, bone: 2, matrix: [[1.1475, 0, 0], [0, 1.1475, 0], [0, 0, 1.1475], [0, 0, 0]]}
        expect: {path: "frames[1].components[2].transform"}
    fixed: {}
  - code: RTM304
    slug: transform-mirror
    severity: warning
    summary: A matrix with a negative determinant (a mirror).
    path: "frames[*].components[*].transform"
    doc: >-
      A negative determinant mirrors the bone: its mesh turns inside out, so faces show
      their backs and lighting flips. No real file has one. It usually comes from a rig
      mirrored by a negative scale, or from converting between left- and right-handed axes
      (Y up in the game) without fixing the handedness. Mirror the rig by rotation instead,
      or fix the axis conversion.
    examples:
      pass:
        transforms:
          - {frame: 1, bone: 2, matrix: [[0, 0, -1], [0, 1, 0], [1, 0, 0], [0, 0, 0]]}
      fail:
        transforms:
          - {frame: 1, bone: 2, matrix: [[-1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]}
        expect: {path: "frames[1].components[2].transform"}
  - code: RTM306
    slug: displacement-nonfinite
    severity: error
    summary: A NaN or infinite displacement.
    path: displacement
    doc: >-
      The displacement (the spec's Vertex) is how far the whole animation moves the character
      per cycle; the game adds it to the position every loop, so a NaN or infinity sends the
      unit to an undefined position. It comes from an exporter dividing by a zero cycle length.
      Set it to the real step length, or to 0 for an animation in place.
    examples:
      pass:
        displacement: ["-0.0", 0, -1.62]
      fail:
        displacement: [0, 0, "nan"]
        expect: {path: displacement}
  # --- 4xx: against a skeleton (only with `--skeleton`) -------------------------------------
  - code: RTM401
    slug: skeleton-unknown-bone
    severity: error
    summary: A bone the skeleton lacks.
    path: "bones[*]"
    doc: >-
      Checked against a skeleton (the model's CfgSkeletons entry, or the game's built-in
      character skeleton): the animation has a track for a bone the skeleton does not have,
      not even ignoring case. The game drops that track, so its motion is lost; often a
      renamed bone or an animation made for another model. Rename the bone to the skeleton's
      name, or check against the right skeleton.
    examples:
      pass:
        skeleton: [[Pelvis, ""], [Spine, Pelvis], [Spine1, Spine]]
      fail:
        skeleton: [[Pelvis, ""], [Spine, Pelvis]]
        expect: {path: "bones[2]"}
  - code: RTM402
    slug: skeleton-bone-case
    severity: warning
    summary: A bone that matches a skeleton bone only ignoring case.
    path: "bones[*]"
    doc: >-
      The game ignores case, so the bone plays; tools that compare names exactly (some
      editors, converters, scripts) treat it as unknown. Use the skeleton's spelling.
    fix: safe
    fix-doc: >-
      Renames the bone to the skeleton's spelling: the header's name and every frame's name
      field that spells it ignoring case (a frame naming another bone, RTM201's, stays); the
      padding stays. Safe: the game matches bone names ignoring case. A BMTR file spells
      every name in lower case (as the game's binariser writes them), so there the fix
      changes nothing.
    examples:
      pass:
        skeleton: [[Pelvis, ""], [Spine, Pelvis], [Spine1, Spine]]
      fail:
        skeleton: [[pelvis, ""], [Spine, pelvis], [Spine1, Spine]]
        expect: {path: "bones[0]"}
    fixed: {bones: [pelvis, Spine, Spine1]}
  - code: RTM403
    slug: skeleton-missing-bone
    severity: info
    summary: A skeleton bone the file does not animate.
    path: bones
    doc: >-
      A bone of the skeleton has no track in the animation; the message names it. The game
      keeps that bone in its rest pose (or the pose of another animation layered on top),
      which is normal for gestures and hand poses that animate part of the body, and a
      mistake for a full-body animation (a limb that stays stiff). Informational: add a
      track for the bone if it should move.
    examples:
      pass:
        skeleton: [[Pelvis, ""], [Spine, Pelvis], [Spine1, Spine]]
      fail:
        skeleton: [[Pelvis, ""], [Spine, Pelvis], [Spine1, Spine], [Spine2, Spine1]]
        expect: {path: bones}
  # --- 5xx: properties (the RTM_MDAT block) -----------------------------------------------
  - code: RTM501
    slug: property-phase
    severity: warning
    summary: A property phase outside [0, 1] or not finite.
    path: "properties[*].phase"
    doc: >-
      A property (e.g. a `StepSound` event) is tied to a point of the animation, a fraction
      from 0 to 1 like the frame times. A phase outside, NaN or infinite is never reached, so
      the event (the foot-step sound) never fires. Put the phase inside [0, 1].
    fix: unsafe
    fix-doc: >-
      Clamps the reported phases into [0, 1] (an infinity to its end); a NaN phase stays,
      as there is no nearest phase. Unsafe: an event that never fired now fires, at the start
      or the end, and the author may have meant another point (1.25 for 0.25).
    examples:
      pass:
        properties: [[0.5, StepSound, ""]]
      fail:
        properties: [[1.5, StepSound, ""]]
        expect: {path: "properties[0].phase"}
    fixed: {properties: [[1, StepSound, ""]]}
  - code: RTM502
    slug: property-name-empty
    severity: warning
    summary: A property with an empty name.
    path: "properties[*].name"
    doc: >-
      The game dispatches a property by its name (e.g. `StepSound`); one without a name does
      nothing, and tools that key properties by name lose it. Usually a property left
      half-filled in the exporter. Name it, or remove it.
    examples:
      pass:
        properties: [[0.5, StepSound, ""]]
      fail:
        properties: [[0.5, "", ""]]
        expect: {path: "properties[0].name"}
