# schemas/bmtr.yaml: the binarised RTM format (BMTR versions 3, 4, 5) and the rules
# `rtmschema check` applies to binarised files. Same keys as schemas/rtm.yaml (see its header);
# read together with it by rtmschema.schema (rule codes are unique across both files). The
# generated docs: docs/bmtr.md (the layout) and docs/rules.md (all rules).
#
# Differences from rtm.yaml:
# - `doc-ref` names a section of the facts note (`format-facts.md: ...`) or of the community
#   wiki page "Rtm Binarised File Format" (`wiki: ...`,
#   https://community.bistudio.com/wiki/Rtm_Binarised_File_Format).
# - Our key `-size` (on a field): a size Kaitai cannot compute, as text. The data of a
#   compressed array is either raw or an LZO1X stream that carries no length of its own (it
#   ends with its end-of-stream instruction), so Kaitai can only describe it with a custom
#   process; rtmschema.bmtr.lzo finds its end.
# - Half floats have no Kaitai type: they are `u2` here, read as IEEE 754 binary16.
#
# The example language of rtm.yaml, plus (for these rules) the key
#   bmtr: {version: 3|4|5, compress: bool, n_bones: N, n_times: N,
#          frame_bones: [{frame: f, count: n}],
#          quaternions: [{frame: f, bone: b, xyzw: [x, y, z, w]}],
#          translations: [{frame: f, bone: b, xyz: [x, y, z]}]}
# which writes a BMTR file instead (rtmschema.bmtr.writer; default version 5, raw arrays) of
# the example's bones (default pelvis, spine, spine1: lower case, as binarised files spell
# them), times, displacement and properties (written as keystones of type -1), every bone
# at rest (unit quaternion, no translation) unless `quaternions` / `translations` set one
# relative pose. `n_bones` is the header's first bone count, `n_times` the frame-time count
# (times cut or padded with 1.0), `frame_bones` a frame's own bone count (records cut or
# padded with rest poses). `raw` works on the BMTR bytes too, and takes
# `overwrite: [{at: offset, hex: "..."}]` (applied before `truncate`). Without `skeleton` the
# file is converted through OFP2_ManSkeleton and the skeleton rules (RTM4xx) do not run.

meta:
  id: bmtr
  title: RTM skeletal animation, binarised (BMTR versions 3, 4, 5)
  application: Arma 2, Arma 3 (Bohemia Interactive)
  file-extension: rtm
  license: MIT
  endian: le
doc: |
  What the game ships (about 99% of its own animation files): the bones by name, the frame
  times, then per frame one compressed array of 14-byte poses, each bone's rotation (a
  quaternion) and translation relative to its parent bone. Converting to the plain format's
  absolute 4x3 matrices needs the skeleton's hierarchy (rtmschema uses OFP2_ManSkeleton unless
  told otherwise). Arrays of 1024 bytes or more are LZO1X-compressed in versions 3 and 4; in
  version 5 a flag byte says. Version 4 added keystones (the plain format's properties).
doc-ref:
  - "format-facts.md: BMTR, the binarised form (what the game ships)"
  - "wiki: Binarised format"
  - "format-facts.md: Files are what their bytes say"
-grammar: BmtrFile
-terminated: true
seq:
  - id: type
    -grammar: Type
    contents: BMTR
    doc: The format's signature.
    doc-ref: "wiki: RTMBHeader"
    -rules: [RTM001]
  - id: version
    -grammar: Version
    type: u4
    valid: {any-of: [3, 4, 5]}
    doc: 3 = Arma 2 (also in Arma 3 mods), 4 and 5 = Arma 3. Another version cannot be read.
    doc-ref: "wiki: Binarised format"
    -rules: [RTM607]
  - id: always1
    -grammar: Always1
    type: u1
    valid: {eq: 1}
    doc: 1 in every file seen; meaning unknown. Not checked.
  - id: displacement
    -grammar: Displacement
    type: xyz_triplet
    doc: Displacement of the whole animation per cycle, the plain format's Vertex.
    doc-ref: "format-facts.md: Displacement (the spec's `Vertex`)"
    -rules: [RTM306]
    -domain:
      range: [-5.0, 5.0]
      floats: {inside: [zero, "-0.0"], outside: [nan, inf, -inf]}
  - id: n_frames
    -grammar: nFrames
    type: u4
    valid: {min: 1}
    doc: Number of frames; frame_times holds as many times.
    -rules: [RTM603]
    -domain:
      range: [1, 400]
      doc: The corpus has 2 to 304 frames.
  - id: generally0
    -grammar: Generally0
    type: u4
    valid: {any-of: [0, 1]}
    doc: 0, or 1 in some 2-frame files; meaning unknown. Not checked.
  - id: n_bones
    -grammar: nBones
    type: u4
    doc: >-
      Number of bones, the same value as no_of_bones in every file seen. rtmschema reads
      no_of_bones names and poses; this one is only compared.
    -rules: [RTM601]
  - id: no_of_bones
    -grammar: NoOfBones
    type: u4
    valid: {expr: "_ == n_bones"}
    doc: Number of bone names, and of poses in every frame.
    -rules: [RTM601]
    -domain:
      range: [1, 256]
      doc: The corpus has 4 to 128 bones (67 in most Arma 3 files).
  - id: bone_names
    -grammar: BoneNames
    type: strz
    encoding: ASCII
    repeat: expr
    repeat-expr: no_of_bones
    doc: >-
      NUL-terminated, one after another (no final double NUL: the count is known), lower
      case in every file seen. The game matches them to the skeleton ignoring case.
    doc-ref: ["wiki: Binarised format", "format-facts.md: Bone names"]
    -rules: [RTM605, RTM607]
    -domain:
      length: [1, 31]
      charset: ascii-name
      doc: At most 32 bytes fit a plain name field; longer names cannot be converted.
  - id: keystones
    -grammar: Keystones
    type: bmtr_keystones
    if: version >= 4
    doc: The keystones block, from version 4 on.
    doc-ref: "wiki: FrameProperty"
  - id: frame_times
    -grammar: FrameTimes
    type: bmtr_times
    doc: The frame times, a compressed array of nFrames floats.
    doc-ref: "wiki: FrameTimes (compressed)"
    -rules: [RTM603]
  - id: frames
    -grammar: Frames
    type: bmtr_frame
    repeat: expr
    repeat-expr: n_frames
    doc: One compressed array of poses per frame, in time order.
    doc-ref: "wiki: FramePosition (compressed)"
    -rules: [RTM002, RTM606, RTM607]
types:
  xyz_triplet:
    -grammar: XYZTriplet
    doc: Three floats.
    seq:
      - id: x
        -grammar: x
        type: f4
        doc: X.
      - id: y
        -grammar: y
        type: f4
        doc: Y (up).
      - id: z
        -grammar: z
        type: f4
        doc: Z.
  bmtr_keystones:
    -grammar: BmtrKeystones
    doc: The keystones (version 4 and later), the plain format's RTM_MDAT properties.
    doc-ref: "wiki: FrameProperty"
    seq:
      - id: zero
        -grammar: Zero
        type: u4
        valid: {eq: 0}
        doc: 0 in every file seen (probably an empty list). Not checked.
      - id: n_frame_properties
        -grammar: nFrameProperties
        type: u4
        doc: Number of keystones.
        -domain:
          range: [0, 16]
      - id: frame_properties
        -grammar: FrameProperties
        type: bmtr_keystone
        repeat: expr
        repeat-expr: n_frame_properties
        doc: The keystones, in file order.
  bmtr_keystone:
    -grammar: BmtrKeystone
    doc: One timed event, e.g. a step sound; converted to a property (phase, name, value).
    doc-ref: "wiki: FrameProperty"
    seq:
      - id: type
        -grammar: Type
        type: s4
        doc: 0 = step sound, -1 = by name. Not kept by the conversion (plain properties have none).
      - id: name
        -grammar: Name
        type: strz
        encoding: ASCII
        doc: The keystone's name, NUL-terminated.
        -domain:
          length: [1, 32]
          charset: ascii-name
      - id: phase
        -grammar: Phase
        type: f4
        valid: {expr: "_ >= 0.0 and _ <= 1.0"}
        doc: The point of the animation (a fraction) the keystone is tied to.
        -rules: [RTM501]
        -domain:
          range: [0.0, 1.0]
      - id: value
        -grammar: Value
        type: strz
        encoding: ASCII
        doc: The keystone's value, NUL-terminated; often empty.
        -domain:
          length: [0, 32]
  bmtr_times:
    -grammar: BmtrTimes
    doc: A compressed array of f4, the frame times.
    doc-ref: ["wiki: FrameTimes (compressed)", "format-facts.md: BMTR, the binarised form (what the game ships)"]
    seq:
      - id: n_elements
        -grammar: nElements
        type: u4
        valid: {expr: "_ == _parent.n_frames"}
        doc: Number of times, nFrames in a good file.
        -rules: [RTM603]
      - id: compressed
        -grammar: Compressed
        type: u1
        if: _parent.version >= 5
        valid: {any-of: [0, 2]}
        doc: Version 5 only. 0 = raw, 2 = LZO1X; before version 5 the data is LZO1X exactly when raw it takes 1024 bytes or more.
        -rules: [RTM607]
      - id: data
        -grammar: Data
        -size: "4 × n_elements raw, or an LZO1X stream"
        doc: n_elements f4, raw or LZO1X-compressed. Times are fractions of the animation, as in plain files.
        -rules: [RTM002, RTM607]
  bmtr_frame:
    -grammar: BmtrFrame
    doc: A compressed array of bmtr_transform, one frame's poses in bone order.
    doc-ref: ["wiki: FramePosition (compressed)", "format-facts.md: BMTR, the binarised form (what the game ships)"]
    seq:
      - id: n_elements
        -grammar: nElements
        type: u4
        valid: {expr: "_ == _parent.no_of_bones"}
        doc: Number of poses. The wiki says the engine ignores it and it must be nBones.
        -rules: [RTM602]
      - id: compressed
        -grammar: Compressed
        type: u1
        if: _parent.version >= 5
        valid: {any-of: [0, 2]}
        doc: As in bmtr_times.
        -rules: [RTM607]
      - id: data
        -grammar: Data
        -size: "14 × n_elements raw, or an LZO1X stream"
        doc: n_elements bmtr_transform records, raw or LZO1X-compressed.
        -rules: [RTM002, RTM604, RTM607]
  bmtr_transform:
    -grammar: BmtrTransform
    doc: >-
      One bone's pose relative to its parent. Converted to a plain absolute matrix as public
      readers do: the rotation conjugated and turned half a turn about Y, the translation
      (-x, y, -z), then composed down the skeleton's hierarchy (child @ parent).
    doc-ref: "format-facts.md: BMTR, the binarised form (what the game ships)"
    seq:
      - id: quaternion
        -grammar: Quaternion
        type: s2
        repeat: expr
        repeat-expr: 4
        doc: x y z w, each divided by 16384; a unit quaternion.
        -rules: [RTM604]
        -domain:
          range: [-16384, 16384]
      - id: translation
        -grammar: Translation
        type: u2
        repeat: expr
        repeat-expr: 3
        doc: x y z in metres, IEEE 754 binary16 (half floats).
        -domain:
          range: [-2.0, 2.0]

rules:
  # --- 6xx: binarised files (BMTR) ----------------------------------------------------------
  - code: RTM601
    slug: bmtr-bone-counts
    severity: warning
    summary: The header's two bone counts (nBones, NoOfBones) disagree.
    path: header.nBones
    doc: >-
      A BMTR header gives the number of bones twice, and every file seen has them equal.
      rtmschema (like the other readers) reads NoOfBones names and poses; a reader that takes
      nBones instead reads the wrong number of names and loses its place, so other tools may
      fail or show garbage. It is a sign of a broken or hand-edited file. Re-binarise the
      animation from its plain source.
    examples:
      pass:
        bmtr: {}
      fail:
        bmtr: {n_bones: 4}
        expect: {path: header.nBones}
  - code: RTM602
    slug: bmtr-frame-bones
    severity: error
    summary: A frame holds another number of poses than the header has bones.
    path: "frames[*].nElements"
    doc: >-
      Each frame's array must hold one pose per bone, in header order (the wiki: the count
      "always must be the nBones value"). With fewer or more poses it is not known which bones
      they belong to, so `rtmschema.loads` refuses the file; the checker reports every such
      frame and checks the frames before the first one. The game's behaviour is undefined. It
      comes from a broken binariser or a damaged file. Re-binarise the animation.
    examples:
      pass:
        bmtr: {}
      fail:
        bmtr:
          frame_bones: [{frame: 2, count: 2}]
        # the frames before frame 2 are checked: their last time is 0.5, not 1
        expect: {path: "frames[2].nElements", also: [{code: RTM105, path: "frames[1].time"}]}
  - code: RTM603
    slug: bmtr-time-count
    severity: error
    summary: The frame-time array holds another count than nFrames.
    path: times.nElements
    doc: >-
      The frame times must be as many as the frames; otherwise the frames cannot be paired
      with their times, so `rtmschema.loads` refuses the file and the checker checks only the
      frames that have a time. The game may play the frames at the wrong moments or read past
      the times. Re-binarise the animation.
    examples:
      pass:
        bmtr: {}
      fail:
        times: [0, 0.5, 1, 1]
        bmtr: {n_times: 3}
        expect: {path: times.nElements}
  - code: RTM604
    slug: bmtr-quaternion-length
    severity: warning
    summary: A pose's quaternion is far from unit length.
    path: "frames[*].components[*].quaternion"
    parameters:
      tolerance:
        default: 0.01
        doc: >-
          The largest | |q| - 1 | allowed. The 16-bit components alone give errors below
          1e-4; the 8 corpus BMTR files (37,284 poses) reach 0.0019 (a rope animation), 99.9%
          of them below 0.0015. 0.01, five times the worst real file, keeps them quiet and
          catches a quaternion that is not a rotation.
    doc: >-
      A rotation is a unit quaternion. One far from unit length scales or shears the bone
      when converted (the formula assumes unit length; rtmschema converts it as stored, as
      other readers do, so the plain transform rules RTM302/RTM303 may report the matrix as
      well), and the game's interpolation between frames goes wrong. It comes from a
      binariser that did not normalise, or from damaged data. Reported once per frame and
      bone; on LZO1X-compressed frames the offset is the frame's stream. Normalise the
      rotations and re-binarise.
    examples:
      pass:
        bmtr:
          quaternions: [{frame: 1, bone: 2, xyzw: [0, 0.7071068, 0, 0.7071068]}]
      fail:
        bmtr:
          quaternions: [{frame: 1, bone: 2, xyzw: [0, 0, 0, 0.9]}]
        expect: {path: "frames[1].components[2].quaternion"}
  - code: RTM605
    slug: bmtr-unknown-bone
    severity: warning
    summary: A bone the conversion's skeleton lacks, converted as a root.
    path: "bones[*]"
    doc: >-
      BMTR poses are relative to the parent bone, so converting them to the plain format's
      absolute matrices needs the skeleton's hierarchy (OFP2_ManSkeleton unless `--skeleton`
      names another). A bone the skeleton does not have, ignoring case, is converted as if it
      had no parent: right for a proxy such as `camera` that hangs on the model's origin,
      wrong for a bone of another skeleton (a vehicle's, a custom rig's), whose converted
      pose then misses its parents' motion. With `--skeleton`, RTM401 reports these bones
      instead. Check with the model's skeleton (`--skeleton model.cfg:Class`). One finding
      a file, at the first such bone, naming the first eight and counting the rest.
    examples:
      pass:
        bmtr: {}
      fail:
        bones: [pelvis, spine, tail]
        bmtr: {}
        expect: {path: "bones[2]"}
  - code: RTM606
    slug: bmtr-trailing-bytes
    severity: error
    summary: Bytes after the last frame of a BMTR file.
    path: "frames[*]"
    doc: >-
      The frames end the file; bytes after the last one mean that a count or an LZO1X stream
      does not say what the writer meant (a frame lost, a stream cut short) or that another
      file was appended. `rtmschema.loads` refuses the file; the checker checks what the
      counts describe. The BMTR counterpart of RTM003. Re-binarise the animation.
    examples:
      pass:
        bmtr: {}
      fail:
        bmtr: {}
        raw: {append_hex: "00000000"}
        expect: {path: "frames[3]"}
  - code: RTM607
    slug: bmtr-undecodable
    severity: error
    summary: BMTR data that cannot be decoded or converted.
    path: "*"
    doc: >-
      The bytes are there but cannot be read: an unknown version (not 3, 4 or 5), a
      compression flag other than 0 or 2, a corrupt LZO1X stream or one that gives another
      size than declared, or a bone name (keystone text) longer than the plain format holds
      (32 and 255 bytes). The finding gives the offset and field; the checker checks what came
      before it. Usually a damaged file, or a newer format than rtmschema knows.
    examples:
      pass:
        bmtr: {version: 4}
      fail:
        bmtr: {}
        raw:
          overwrite: [{at: 4, hex: "06000000"}]
        expect: {path: header.Version}
  - code: RTM608
    slug: bmtr-memory-limit
    severity: error
    summary: A BMTR file whose declared counts would take more memory than the limit.
    path: "*"
    doc: >-
      A binarised file declares its counts up front (bone names, keystones, frames of poses)
      and its LZO1X arrays can decompress to up to 256 times their size, so a small file can
      declare gigabytes. rtmschema charges what the counts would take before it allocates
      anything (about 288 bytes per pose, 128 per name, 512 per keystone, every decompressed
      array) against the limit, `rtmschema.limits.Limits`: 64 times the file's size, at least
      64 MiB and at most 4 GiB unless raised. Beyond it the file is refused (a `LimitError`
      from `rtmschema.loads`) instead of ending in a MemoryError; the finding names the count
      and the limit, and the checker checks what came before it. Real animations take a few
      MB; a file that trips this is damaged or hostile. If it is real, raise the limit.
    examples:
      pass:
        bmtr: {}
      fail:
        bmtr: {}
        # 6000 frames of 15000 (empty) names in a 50 kB file: about 24 GiB of poses
        raw:
          overwrite: [{at: 21, hex: "70170000"}, {at: 29, hex: "983a0000983a0000"}]
          truncate: 37
          append_zeros: 50000
        expect: {path: header.nFrames, also: [{code: RTM603, path: times.nElements}, {code: RTM605, path: "bones[0]"}]}

# How rtmschema writes BMTR (rtmschema.bmtr.writer): rendered into docs/bmtr.md after the
# layout. `{NAME}` is the writer's constant of that name.
-writing:
  - title: What is written
    doc: >-
      `rtmschema binarize IN -o OUT` and `rtmschema.dumps(anim, format="BMTR", version=5,
      skeleton=None)` write each bone's pose relative to its parent in the skeleton
      (OFP2_ManSkeleton unless told otherwise): the exact inverse of the conversion above,
      with its conventions. A bone the skeleton lacks is a root (its pose is its absolute
      matrix); a skeleton parent the file lacks is skipped, the pose being relative to the
      nearest ancestor the file has. Bone names are written in lower case, as in every
      binarised file. The header's unknown fields get the values real files have: Always1 1,
      Generally0 1 for a 2-frame animation and 0 otherwise (every corpus file), Zero 0. The
      properties become keystones of type -1 (by name); a property read from a keystone keeps
      its type. Version 3 has no keystones, so an animation with properties is refused there.
  - title: The quaternion and its signs
    doc: >-
      The reader builds a pose's plain matrix from x y z w as the column-vector rotation of
      the quaternion with the elements 12, 21, 23 and 32 negated (the rotation conjugated and
      turned half a turn about Y), and its translation as (-x, y, -z); both flips are their
      own inverse. The writer reads x², y² and z² off the diagonal, which fixes them whatever
      the quaternion's length, and the rest from the products with the largest of x, y, z, so
      a quaternion stored off unit length comes back as stored. Below a length of
      {SMALL_ROTATION} of x y z the matrix holds w only in products with them, and the unit
      quaternion is written. Where the reader's formula does not give the matrix back (within
      {IMAGE_TOLERANCE} an element: skew or scale, which a quaternion cannot hold) the unit
      quaternion of the nearest rotation is written (Bar-Itzhack's method), and that bone's
      children are made relative to the pose a reader will decode, so that they keep their own
      absolute pose instead of inheriting the skew. The sign is chosen so that w >= 0, as in all
      but 2 of the corpus's 37,284 poses; the components are rounded to the nearest 1/16384, as
      Binarize does (the corpus's plain and binarised twin).
  - title: Translations
    doc: >-
      Half floats as Binarize writes them (the same twin): toward zero, and a magnitude below
      the smallest normal half float (2^-14) as +0 (no corpus file holds a subnormal or -0.0).
      A value within 1/64 of a step of a half float (float32 noise of a pose read from BMTR)
      is that half float. A translation beyond {HALF_MAX} m relative to its parent is refused,
      naming frame, bone and value.
  - title: The compression rule per version
    doc: >-
      Versions 3 and 4 have no flag: readers decompress an array exactly when its raw data takes
      {BMTR_LZO_THRESHOLD} bytes or more, so the writer compresses exactly those. Version 5 has
      the flag, and real files set it thus: LZO1X when the raw data takes at least
      {V5_MIN_SIZE} bytes and the stream is below {V5_PERCENT}% of it. Measured on the corpus's
      564 version-5 arrays: every compressed one saved at least 4% (the closest 887 of 924
      bytes), arrays of 56 and 164 bytes stayed raw though LZO1X shrinks them by 15 to 75%, and
      the smallest compressed one takes 924 bytes (so the minimum lies in 165 .. 924). With
      lzokay's compressor (the library the reader uses) the rule gives 562 of the 564 arrays
      their flag; Binarize's compressor, a few bytes better on the other two, took them under
      the ratio. An array that has too few repeated byte pairs to save that much is not handed
      to the compressor (each LZO1X match costs at least 2 bytes and repeats a pair per byte
      but one). The streams are lzokay's, which differ from Binarize's by a few bytes.
  - title: What precision is lost
    doc: >-
      A quaternion component is one of 32769 steps of 1/16384: about 0.007 degrees per bone,
      and the corpus's plain animations of the man skeleton come back within 0.03 degrees of
      their matrices' nearest rotations. A half float keeps 11 significant bits: a step of 0.49
      mm from 0.5 to 1 m, 0.98 mm from 1 to 2 m, and rounding toward zero can lose one step; the
      same animations come back within 1.1 mm. Skew and scale are lost altogether: a matrix
      beyond the tolerances of RTM302 (skew), RTM303 (scale) or RTM304 (a mirror), or one not
      finite (RTM301), is refused, naming frame and bone, unless `--orthonormalize` (then its
      nearest rotation is written); within them, its nearest rotation is written. A BMTR file's
      matrices binarise again to its quaternions within 1 step (sign aside) and its translations
      within 1 half-float step, except a quaternion stored off unit length with x y z shorter
      than {SMALL_ROTATION}, whose w its matrix does not hold (495 poses of one corpus file: w
      up to 6 steps off). `rtmschema binarize --report` prints, per bone, the largest rotation
      error (against the given matrix's nearest rotation) and translation error a reader will
      see, the skew and scale dropped, and the file sizes.
  - title: Byte for byte
    doc: >-
      A BMTR file loaded and dumped again at its own version through the same hierarchy gives
      back its bytes: the writer keeps the file's records and stored arrays (LZO1X streams as
      they are) for every pose that still decodes to the animation's matrix, its parent's
      unchanged too, and writes the rest fresh. `convert --format BMTR`, `build` of a BMTR
      file's text form and `dumps(anim, format=anim.format, version=anim.version)` keep a BMTR
      file BMTR.
