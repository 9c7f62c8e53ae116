# Mutants that no input can tell from the original (tools/mutate.py, docs/mutation.md).
# Keyed by the module, the original line and the mutated line (both stripped), so an
# entry follows its line when code moves; a changed line drops its entry, and the
# mutant shows as a survivor until it is judged again.
#
# Reasons that recur:
# - AXIS: the array has two dimensions, so axis +1 is axis -1.
# - NONZERO: np.nonzero of a 1-D array returns a 1-tuple, so [-1] is [0].
# - NUL: the byte at a name's length is its NUL (0); including it in a "bytes after
#   the name" mask or a name key changes nothing (and a 32-byte name has no column 32).
# - DEFAULTS: BmtrData's only maker, reader._data, passes every field, so its
#   dataclass defaults are never used.
# - SPANPATHS: BmtrData.span_of is asked the paths its docstring names: after an
#   array (times, frames[f]) comes at most one segment (a field or an index), and
#   under frames[f].components a bone index first.
# - TAKE: walk.take raises only for a field the data cuts; when the bytes are all
#   there (to exactly the end of the data) the extra call returns and changes nothing.
# - RESHAPE: numpy takes any negative size in reshape as the one unknown one, so -2 is -1.
- module: rtmschema/checks/rules/names.py
  line: return np.where(zero.any(-1), zero.argmax(-1), NAME_SIZE)
  mutant: return np.where(zero.any(+1), zero.argmax(-1), NAME_SIZE)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: return np.where(zero.any(-1), zero.argmax(-1), NAME_SIZE)
  mutant: return np.where(zero.any(-1), zero.argmax(+1), NAME_SIZE)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: padded[differs] = (np.where(_COLUMNS > odd_lengths[:, None], odd, 0) != 0).any(-1)
  mutant: padded[differs] = (np.where(_COLUMNS > odd_lengths[:, None], odd, 0) != 0).any(+1)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: same_folded = (_fold(names.frame_keys) == _fold(names.keys[b])).all(-1)
  mutant: same_folded = (_fold(names.frame_keys) == _fold(names.keys[b])).all(+1)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: in_header = (np.where(_COLUMNS > names.lengths[:, None], header, 0) != 0).any(-1)
  mutant: in_header = (np.where(_COLUMNS > names.lengths[:, None], header, 0) != 0).any(+1)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(bad.any(-1))[0]:'
  mutant: 'for b in np.nonzero(bad.any(+1))[0]:'
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: padded[differs] = (np.where(_COLUMNS > odd_lengths[:, None], odd, 0) != 0).any(-1)
  mutant: padded[differs] = (np.where(_COLUMNS >= odd_lengths[:, None], odd, 0) != 0).any(-1)
  reason: NUL.
- module: rtmschema/checks/rules/names.py
  line: in_header = (np.where(_COLUMNS > names.lengths[:, None], header, 0) != 0).any(-1)
  mutant: in_header = (np.where(_COLUMNS >= names.lengths[:, None], header, 0) != 0).any(-1)
  reason: NUL.
- module: rtmschema/checks/rules/names.py
  line: return np.where(_COLUMNS < lengths[..., None], fields, 0).astype(np.uint8)
  mutant: return np.where(_COLUMNS <= lengths[..., None], fields, 0).astype(np.uint8)
  reason: NUL (the key then keeps the NUL itself, which is 0 anyway).
- module: rtmschema/checks/rules/names.py
  line: 'for i in np.nonzero(same_folded == by_case)[0]:'
  mutant: 'for i in np.nonzero(same_folded == by_case)[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(ctx.header_names[:, 0] == 0)[0]:'
  mutant: 'for b in np.nonzero(ctx.header_names[:, 0] == 0)[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(_lengths(ctx.header_names) == NAME_SIZE)[0]:'
  mutant: 'for b in np.nonzero(_lengths(ctx.header_names) == NAME_SIZE)[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(in_header | (in_frames > 0))[0].tolist():'
  mutant: 'for b in np.nonzero(in_header | (in_frames > 0))[ -1].tolist():'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(bad.any(-1))[0]:'
  mutant: 'for b in np.nonzero(bad.any(-1))[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: found = ", ".join(f"0x{keys[b, i]:02X} at {i}" for i in np.nonzero(bad[b])[0])
  mutant: found = ", ".join(f"0x{keys[b, i]:02X} at {i}" for i in np.nonzero(bad[b])[ -1])
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: return repr(key.tobytes().split(b"\0", 1)[0].decode(ENCODING))
  mutant: return repr(key.tobytes().split(b"\0", 2)[0].decode(ENCODING))
  reason: The first part of a split is the same for any split count from 1.
- module: rtmschema/checks/rules/names.py
  line: '@dataclass(frozen=True)'
  mutant: '@dataclass(frozen=False)'
  reason: _Names is made once per file, never assigned to and never hashed.
- module: rtmschema/checks/rules/names.py
  line: 'for word in words[1:]:'
  mutant: 'for word in words[ 0:]:'
  reason: The first word is OR-ed in twice; x | x is x.
- module: rtmschema/checks/rules/names.py
  line: n_name = min(4, (int(lengths.max(initial=0)) + 8) // 8)
  mutant: n_name = min(4, (int(lengths.max(initial=0)) + 8) * 8)
  reason: More words than needed only compare bytes past every NUL, which expect masks to zero; there are 4 words.
- module: rtmschema/checks/rules/names.py
  line: n_name = min(4, (int(lengths.max(initial=0)) + 8) // 8)
  mutant: n_name = min( 5, (int(lengths.max(initial=0)) + 8) // 8)
  reason: A 32-byte field has 4 words; slicing to 5 takes the same 4.
- module: rtmschema/checks/rules/names.py
  line: n_name = min(4, (int(lengths.max(initial=0)) + 8) // 8)
  mutant: n_name = min(4, (int(lengths.max(initial= 1)) + 8) // 8)
  reason: (0 + 8) // 8 and (1 + 8) // 8 are both 1; the initial value counts only when every name is empty or there are none.
- module: rtmschema/checks/rules/names.py
  line: n_name = min(4, (int(lengths.max(initial=0)) + 8) // 8)
  mutant: n_name = min(4, (int(lengths.max(initial=0)) + 9) // 8)
  reason: At most one more word, past every NUL, which expect masks to zero.
- module: rtmschema/checks/rules/names.py
  line: n_name = min(4, (int(lengths.max(initial=0)) + 8) // 8)
  mutant: n_name = min(4, (int(lengths.max(initial=0)) + 8) // 7)
  reason: At least as many words as // 8; the extra ones lie past every NUL, which expect masks to zero.
- module: rtmschema/checks/rules/times.py
  line: 'for i in np.nonzero((t[1:] < t[:-1]) & _finite_pairs(t))[0] + 1:'
  mutant: 'for i in np.nonzero((t[1:] < t[:-1]) & _finite_pairs(t))[ -1] + 1:'
  reason: NONZERO.
- module: rtmschema/checks/rules/times.py
  line: 'for i in np.nonzero((t[1:] == t[:-1]) & _finite_pairs(t))[0] + 1:'
  mutant: 'for i in np.nonzero((t[1:] == t[:-1]) & _finite_pairs(t))[ -1] + 1:'
  reason: NONZERO.
- module: rtmschema/checks/rules/times.py
  line: 'for i in np.nonzero(((t < 0) | (t > 1)) & np.isfinite(t))[0]:  # non-finite: RTM104''s'
  mutant: 'for i in np.nonzero(((t < 0) | (t > 1)) & np.isfinite(t))[ -1]:  # non-finite: RTM104''s'
  reason: NONZERO.
- module: rtmschema/checks/rules/times.py
  line: 'for i in np.nonzero(~np.isfinite(t))[0]:'
  mutant: 'for i in np.nonzero(~np.isfinite(t))[ -1]:'
  reason: NONZERO.
- module: rtmschema/fileio.py
  line: umask = os.umask(0)
  mutant: umask = os.umask( 1)
  reason: os.umask returns the previous mask, which is what is kept, and the next line restores it; nothing is created in between.
- module: rtmschema/fileio.py
  line: umask = os.umask(0)
  mutant: umask = os.umask( -1)
  reason: os.umask returns the previous mask, which is what is kept, and the next line restores it; nothing is created in between.
- module: rtmschema/checks/rules/transforms.py
  line: ratio = abs(dot) / norm if 0 < norm < math.inf else 0.0
  mutant: ratio = abs(dot) / norm if 0 < norm <= math.inf else 0.0
  reason: 'An infinite norm gives |dot| / inf, which is 0, or NaN for an infinite dot, which the next line turns into 0: the same 0.0 either way.'
- module: rtmschema/checks/rules/transforms.py
  line: off = ((axes.length2 < (1 - tol) ** 2) | (axes.length2 > (1 + tol) ** 2)).any(0)
  mutant: off = ((axes.length2 <= (1 - tol) ** 2) | (axes.length2 > (1 + tol) ** 2)).any(0)
  reason: The squared lengths are float32 and (1 - 0.02)**2 (the shipped tolerance; the checker uses the schema's defaults) is a float64 that no float32 equals, so < and <= agree.
- module: rtmschema/checks/rules/transforms.py
  line: off = ((axes.length2 < (1 - tol) ** 2) | (axes.length2 > (1 + tol) ** 2)).any(0)
  mutant: off = ((axes.length2 < (1 - tol) ** 2) | (axes.length2 >= (1 + tol) ** 2)).any(0)
  reason: The squared lengths are float32 and (1 + 0.02)**2 (the shipped tolerance) is a float64 that no float32 equals, so > and >= agree.
- module: rtmschema/checks/rules/transforms.py
  line: return ratio if math.isfinite(ratio) else 0.0
  mutant: return ratio if math.isfinite(ratio) else 1.0
  reason: 'Unreachable with a finite norm: |dot| <= norm up to rounding, and a dot that overflows comes from axes whose squared lengths overflow too, which makes the norm infinite and is handled on the
    line before.'
- module: rtmschema/bmtr/codec.py
  line: '@dataclass(frozen=True, eq=False)'
  mutant: '@dataclass(frozen=True, eq=True)'
  reason: Nothing in rtmschema compares two Decoded or BmtrSource values (eq=False keeps == from comparing their numpy arrays, by identity instead).
- module: rtmschema/bmtr/lzo.py
  line: lo = mid + 1
  mutant: lo = mid + 0
  reason: 'The search keeps lo <= t < hi (t the index of the true end); an overrun at mid means mid < t, so hi > mid + 1 and the next mid is larger: it ends at t, a step later.'
- module: rtmschema/decoded.py
  line: 'plain_offset: int = 0  # where RTM_0101 starts (after any MDAT block)'
  mutant: 'plain_offset: int = 1  # where RTM_0101 starts (after any MDAT block)'
  reason: Only a BMTR Decoded is made without it, and that one answers offset_of from its bmtr, never reading plain_offset.
- module: rtmschema/checks/rules/transforms.py
  line: finite = np.isfinite(m).all((-1, -2))
  mutant: finite = np.isfinite(m).all((-1, +2))
  reason: 'The matrices are (F, B, 4, 3): axis +2 is axis -2.'
- module: rtmschema/checks/rules/transforms.py
  line: '@dataclass(frozen=True)'
  mutant: '@dataclass(frozen=False)'
  reason: _Axes is made once per file, never assigned to and never hashed.
- module: rtmschema/checks/rules/transforms.py
  line: ratio = abs(dot) / norm if 0 < norm < math.inf else 0.0
  mutant: ratio = abs(dot) / norm if 0 < norm < math.inf else -1.0
  reason: Only the largest |cos| of a matrix is reported, and a skewed matrix has a pair above the tolerance, so a -1 for an undefined pair is never the largest, as 0 is not.
- module: rtmschema/checks/rules/transforms.py
  line: return ratio if math.isfinite(ratio) else 0.0
  mutant: return ratio if math.isfinite(ratio) else -1.0
  reason: Only the largest |cos| of a matrix is reported, and a skewed matrix has a pair above the tolerance, so a -1 for an undefined pair is never the largest, as 0 is not.
- module: rtmschema/decoded.py
  line: 'plain_offset: int = 0  # where RTM_0101 starts (after any MDAT block)'
  mutant: 'plain_offset: int = -1  # where RTM_0101 starts (after any MDAT block)'
  reason: Only a BMTR Decoded is made without it, and that one answers offset_of from its bmtr, never reading plain_offset.
- module: rtmschema/bmtr/reader.py
  line: '@dataclass(frozen=True, eq=False)'
  mutant: '@dataclass(frozen=True, eq=True)'
  reason: Nothing in rtmschema compares two BmtrData values (eq=False keeps == from comparing their numpy arrays, by identity instead).
- module: rtmschema/bmtr/codec.py
  line: 'if cut is not None and (error is None or cut.offset < error.offset):'
  mutant: 'if cut is not None and (error is None or cut.offset <= error.offset):'
  reason: A cut is at a bone name or keystone text that was read whole; no other fault can start at that offset, since a fault there would have kept it from being read.
- module: rtmschema/bmtr/reader.py
  line: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  mutant: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros(( 1, 0, 4), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes quaternions: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  mutant: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros(( -1, 0, 4), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes quaternions: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  mutant: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 1, 4), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes quaternions: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  mutant: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, -1, 4), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes quaternions: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  mutant: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 5), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes quaternions: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  mutant: 'quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes quaternions: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  mutant: 'translations: np.ndarray = field(default_factory=lambda: np.zeros(( 1, 0, 3), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes translations: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  mutant: 'translations: np.ndarray = field(default_factory=lambda: np.zeros(( -1, 0, 3), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes translations: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  mutant: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 1, 3), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes translations: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  mutant: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, -1, 3), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes translations: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  mutant: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes translations: the default is never made.'
- module: rtmschema/bmtr/reader.py
  line: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))'
  mutant: 'translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2), np.float32))'
  reason: 'read_bmtr, the only maker of BmtrData, always passes translations: the default is never made.'
- module: rtmschema/checks/rules/bmtr.py
  line: 'far = ~(np.abs(length - 1) <= tolerance)  # NaN is far too'
  mutant: 'far = ~(np.abs(length - 1) < tolerance)  # NaN is far too'
  reason: The lengths are float32 and the shipped tolerance 0.01 is a float64 that no float32 equals, so < and <= agree.
- module: rtmschema/layout.py
  line: '@lru_cache(maxsize=64)'
  mutant: '@lru_cache(maxsize= 63)'
  reason: 'A cache''s size: fewer dtypes kept, the same dtypes made.'
- module: rtmschema/layout.py
  line: '@lru_cache(maxsize=64)'
  mutant: '@lru_cache(maxsize= 65)'
  reason: 'A cache''s size: more dtypes kept, the same dtypes made.'
- module: rtmschema/layout.py
  line: sub, start = dtype.fields[name][:2]
  mutant: 'sub, start = dtype.fields[name][: 3]'
  reason: No field of the grammar's dtypes has a title, so the tuple has two items and [:3] is [:2].
- module: rtmschema/bmtr/reader.py
  line: 'trailing: int = 0  # bytes after the last frame'
  mutant: 'trailing: int = 1  # bytes after the last frame'
  reason: read_bmtr, the only maker of BmtrData, always passes trailing.
- module: rtmschema/bmtr/reader.py
  line: 'trailing: int = 0  # bytes after the last frame'
  mutant: 'trailing: int = -1  # bytes after the last frame'
  reason: read_bmtr, the only maker of BmtrData, always passes trailing.
- module: rtmschema/checks/rules/base.py
  line: step = max(1, CHUNK // max(n_bones, 1))
  mutant: step = max(1, CHUNK * max(n_bones, 1))
  reason: CHUNK only sizes the pieces the per-frame analyses (names, transforms) work through; every result is per frame, so one piece of all frames gives the same as many.
- module: rtmschema/checks/rules/base.py
  line: '@dataclass(frozen=True)'
  mutant: '@dataclass(frozen=False)'
  reason: 'Nothing assigns to a Context or hashes one (rules only read it; its memo is a dict filled in place): frozen only guards against a rule that would.'
- module: rtmschema/checks/rules/base.py
  line: return np.frombuffer(self.data, layout.HEADER, count=1, offset=at)[0]
  mutant: return np.frombuffer(self.data, layout.HEADER, count=1, offset=at)[ -1]
  reason: 'frombuffer with count=1 gives one record: [-1] is [0].'
- module: rtmschema/checks/rules/base.py
  line: CHUNK = 16384
  mutant: CHUNK = 16385
  reason: CHUNK only sizes the pieces the per-frame analyses (names, transforms) work through; every result is per frame, so any piece size gives the same.
- module: rtmschema/checks/rules/base.py
  line: CHUNK = 16384
  mutant: CHUNK = 16383
  reason: CHUNK only sizes the pieces the per-frame analyses (names, transforms) work through; every result is per frame, so any piece size gives the same.
- module: rtmschema/checks/rules/base.py
  line: step = max(1, CHUNK // max(n_bones, 1))
  mutant: step = max(1, CHUNK // max(n_bones, 2))
  reason: Only files of no or one bone differ (pieces of CHUNK // 2 frames instead of CHUNK), and the per-frame analyses give the same for any piece size.
- module: rtmschema/checks/rules/base.py
  line: return np.format_float_scientific(x, trim="-", exp_digits=1)
  mutant: return np.format_float_scientific(x, trim="-", exp_digits= 0)
  reason: exp_digits pads the exponent to at least that many digits; every exponent has at least one, so 0 and 1 give the same text.
- module: rtmschema/checks/rules/transforms.py
  line: np.empty((3, n_frames, n_bones), np.float32),
  mutant: np.empty(( 4, n_frames, n_bones), np.float32),
  reason: 'The dot products are written for the three pairs (zip with _PAIRS) and read by pair index: a fourth row is never touched.'
