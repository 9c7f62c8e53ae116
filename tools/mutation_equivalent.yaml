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
# Judged for the walker's bulk records, the codec and the checker (issue 16, this session).
- module: rtmschema/walk.py
  line: 'if p + width == len(view):'
  mutant: 'if p - width == len(view):'
  reason: 'A window at the data''s end that is not recognised as such takes one Python step, which finds
    no record either (or the one there is): the same records.'
- module: rtmschema/walk.py
  line: 'chain = np.stack(rows, axis=1).ravel()[:count + 1]  # where record i starts, i = 0 .. count'
  mutant: 'chain = np.stack(rows, axis=1).ravel()[:count - 1]  # where record i starts, i = 0 .. count'
  reason: 'A window that gives fewer records than it could is followed by the next from where it stopped:
    the same records.'
- module: rtmschema/walk.py
  line: sizes = np.append(sizes, len(self.data) - end)
  mutant: sizes = np.append(sizes, len(self.data) + end)
  reason: 'span_of cuts a length at the data''s end: the size of the string the data ends in only reaches
    further past it.'
- module: rtmschema/walk.py
  line: width = min(len(view) - p, _WINDOW)
  mutant: width = min(len(view) + p, _WINDOW)
  reason: 'A window at the data''s end that is not recognised as such takes one Python step, which finds
    no record either (or the one there is): the same records.'
- module: rtmschema/walk.py
  line: 'for _ in range(count >> _JUMP):  # every 2**_JUMP-th start, until one is none'
  mutant: 'for _ in range(count << _JUMP):  # every 2**_JUMP-th start, until one is none'
  reason: 'The coarse walk stops at the first none: more rounds allowed change nothing.'
- module: rtmschema/walk.py
  line: 'if number is not None and offset + number.size <= len(data):'
  mutant: 'if number is not None and offset + number.size < len(data):'
  reason: 'INLINE: a number that ends at the data''s end is read by the general path instead, which gives
    the same value and end.'
- module: rtmschema/walk.py
  line: 'while left > _BULK:'
  mutant: 'while left >= _BULK:'
  reason: 'BULK: the bulk pass and the Python pass find the same records; only which one takes the last
    64 changes.'
- module: rtmschema/walk.py
  line: 'elif text is not None and (nul := data.find(text[0], offset)) >= 0:'
  mutant: 'elif text is not None and (nul := data.find(text[0], offset)) > 0:'
  reason: 'INLINE: a text whose NUL is the data''s first byte is read by the general path instead, which
    gives the same value and end.'
- module: rtmschema/walk.py
  line: return keys.keys[0] if len(keys.keys) == 1 else None
  mutant: return keys.keys[ -1] if len(keys.keys) == 1 else None
  reason: 'One key: [-1] is [0].'
- module: rtmschema/walk.py
  line: step, need = 1 << 16, count
  mutant: step, need = 2 << 16, count
  reason: 'PERF: the first chunk''s size; any size finds the same terminators.'
- module: rtmschema/walk.py
  line: step, need = 1 << 16, count
  mutant: step, need = 1 << 17, count
  reason: 'PERF: the first chunk''s size; any size finds the same terminators.'
- module: rtmschema/walk.py
  line: step, need = 1 << 16, count
  mutant: step, need = 1 << 15, count
  reason: 'PERF: the first chunk''s size; any size finds the same terminators.'
- module: rtmschema/walk.py
  line: return bool(self.records) or dict.__len__(self) > 0
  mutant: return bool(self.records) or dict.__len__(self) > -1
  reason: 'Places that say they are there when they are not: the lookup that follows finds nothing, as
    without the test.'
- module: rtmschema/walk.py
  line: return struct.unpack(con.fmtstr, raw)[0], offset + con.length
  mutant: return struct.unpack(con.fmtstr, raw)[ -1], offset + con.length
  reason: 'A one-value format: [-1] is [0].'
- module: rtmschema/walk.py
  line: 'elif text is not None and (nul := data.find(text[0], offset)) >= 0:'
  mutant: 'elif text is not None and (nul := data.find(text[0], offset)) >= 1:'
  reason: 'INLINE: a text whose NUL is the data''s first byte is read by the general path instead, which
    gives the same value and end.'
- module: rtmschema/walk.py
  line: starts, end = _chain_loop(self.data, steps, skip, 1, p)
  mutant: starts, end = _chain_loop(self.data, steps, skip, 2, p)
  reason: 'The step past a record longer than the window may take two records in the Python pass: the
    same records.'
- module: rtmschema/walk.py
  line: _BULK = 64
  mutant: _BULK = 65
  reason: 'BULK: the bulk pass and the Python pass find the same records; only which one takes the last
    64 changes.'
- module: rtmschema/walk.py
  line: _WINDOW = 1 << 16
  mutant: _WINDOW = 1 << 17
  reason: 'WINDOW: the window''s size; any size of a record or more gives the same records (a record longer
    than it takes the Python step).'
- module: rtmschema/walk.py
  line: _WINDOW = 1 << 16
  mutant: _WINDOW = 1 << 15
  reason: 'WINDOW: the window''s size; any size of a record or more gives the same records (a record longer
    than it takes the Python step).'
- module: rtmschema/walk.py
  line: _JUMP = 3
  mutant: _JUMP = 4
  reason: 'JUMP: the bulk pass follows 2**_JUMP records at a time and fills in between by numpy; any jump
    of 2 or more records gives the same records.'
- module: rtmschema/walk.py
  line: _JUMP = 3
  mutant: _JUMP = 2
  reason: 'JUMP: the bulk pass follows 2**_JUMP records at a time and fills in between by numpy; any jump
    of 2 or more records gives the same records.'
- module: rtmschema/walk.py
  line: steps.append((skip, -1 if f.term is None else f.term))
  mutant: steps.append((skip, - 2 if f.term is None else f.term))
  reason: 'A u8 length''s marker: any negative terminator is no terminator.'
- module: rtmschema/walk.py
  line: q = np.arange(size + 2, dtype=np.int64)
  mutant: q = np.arange(size + 3, dtype=np.int64)
  reason: One entry more past the none entry, which no offset reaches.
- module: rtmschema/walk.py
  line: 'chain = np.stack(rows, axis=1).ravel()[:count + 1]  # where record i starts, i = 0 .. count'
  mutant: 'chain = np.stack(rows, axis=1).ravel()[:count + 0]  # where record i starts, i = 0 .. count'
  reason: 'A window that gives fewer records than it could is followed by the next from where it stopped:
    the same records.'
- module: rtmschema/walk.py
  line: return chain[:n], int(chain[n]) if n < len(chain) else 0
  mutant: return chain[:n], int(chain[n]) if n < len(chain) else -1
  reason: 'Unreachable: the chain holds count + 1 entries, or one that is none, so n is always less than
    its length.'
- module: rtmschema/walk.py
  line: '@cache'
  mutant: ''
  reason: 'PERF: the cache of a pure function of a construct.'
- module: rtmschema/walk.py
  line: '@cache'
  mutant: ''
  reason: 'PERF: the cache of a pure function of a construct.'
- module: rtmschema/codec.py
  line: reach = min(n_bones, (len(data) - frame_at) // layout.COMPONENT.itemsize + 1)
  mutant: reach = min(n_bones, (len(data) + frame_at) // layout.COMPONENT.itemsize + 1)
  reason: 'LOCATE: the fault is found in a dtype that reaches past the data''s end; a larger one (at most
    the bones the header names, whose names the data holds) finds the same field.'
- module: rtmschema/codec.py
  line: reach = min(n_bones, (len(data) - frame_at) // layout.COMPONENT.itemsize + 1)
  mutant: reach = min(n_bones, (len(data) - frame_at) * layout.COMPONENT.itemsize + 1)
  reason: 'LOCATE: the fault is found in a dtype that reaches past the data''s end; a larger one (at most
    the bones the header names, whose names the data holds) finds the same field.'
- module: rtmschema/codec.py
  line: lengths = np.where(zero.any(-1), zero.argmax(-1), fields.shape[-1]).tolist()
  mutant: lengths = np.where(zero.any(+1), zero.argmax(-1), fields.shape[-1]).tolist()
  reason: AXIS (the name fields are (B, 32)).
- module: rtmschema/codec.py
  line: lengths = np.where(zero.any(-1), zero.argmax(-1), fields.shape[-1]).tolist()
  mutant: lengths = np.where(zero.any(-1), zero.argmax(+1), fields.shape[-1]).tolist()
  reason: AXIS (the name fields are (B, 32)).
- module: rtmschema/codec.py
  line: lengths = np.where(zero.any(-1), zero.argmax(-1), fields.shape[-1]).tolist()
  mutant: lengths = np.where(zero.any(-1), zero.argmax(-1), fields.shape[+1]).tolist()
  reason: AXIS (the name fields are (B, 32)).
- module: rtmschema/codec.py
  line: 'if TYPE_CHECKING:'
  mutant: 'if not TYPE_CHECKING:'
  reason: 'TYPECHECK: what is imported there is named only in annotations, which `from __future__ import
    annotations` never evaluates.'
- module: rtmschema/codec.py
  line: return triplets.view(triplets.dtype[0]).reshape(*triplets.shape, len(triplets.dtype.names))
  mutant: return triplets.view(triplets.dtype[ 1]).reshape(*triplets.shape, len(triplets.dtype.names))
  reason: 'An XYZTriplet''s three fields are all float32: any of them is the view''s dtype.'
- module: rtmschema/codec.py
  line: return triplets.view(triplets.dtype[0]).reshape(*triplets.shape, len(triplets.dtype.names))
  mutant: return triplets.view(triplets.dtype[ -1]).reshape(*triplets.shape, len(triplets.dtype.names))
  reason: 'An XYZTriplet''s three fields are all float32: any of them is the view''s dtype.'
- module: rtmschema/codec.py
  line: return Decoded(_empty(), exc, len(data), 0, Spans(walk))
  mutant: return Decoded(_empty(), exc, len(data), 1, Spans(walk))
  reason: 'A file whose RTM_MDAT block could not be read decodes to an empty animation: its fault is located
    in the block, and no rule finds a plain field in it, so the plain offset is never used.'
- module: rtmschema/codec.py
  line: return Decoded(_empty(), exc, len(data), 0, Spans(walk))
  mutant: return Decoded(_empty(), exc, len(data), -1, Spans(walk))
  reason: 'A file whose RTM_MDAT block could not be read decodes to an empty animation: its fault is located
    in the block, and no rule finds a plain field in it, so the plain offset is never used.'
- module: rtmschema/codec.py
  line: header = np.frombuffer(data, layout.HEADER, count=1, offset=start)[0]
  mutant: header = np.frombuffer(data, layout.HEADER, count=1, offset=start)[ -1]
  reason: 'count=1: [-1] is [0].'
- module: rtmschema/codec.py
  line: error = _truncated(data, layout.names_dtype(have_bones + 1), head_end, ["bones"], claim)
  mutant: error = _truncated(data, layout.names_dtype(have_bones + 2), head_end, ["bones"], claim)
  reason: 'LOCATE: the fault is found in a dtype that reaches past the data''s end; a larger one finds
    the same field.'
- module: rtmschema/codec.py
  line: reach = min(n_bones, (len(data) - frame_at) // layout.COMPONENT.itemsize + 1)
  mutant: reach = min(n_bones, (len(data) - frame_at) // layout.COMPONENT.itemsize + 2)
  reason: 'LOCATE: the fault is found in a dtype that reaches past the data''s end; a larger one (at most
    the bones the header names, whose names the data holds) finds the same field.'
- module: rtmschema/codec.py
  line: displacement = _floats(header["Vertex"][None])[0].copy()
  mutant: displacement = _floats(header["Vertex"][None])[ -1].copy()
  reason: 'One Vertex: [-1] is [0].'
- module: rtmschema/codec.py
  line: out[names_at:frames_at] = kept.names.reshape(-1)
  mutant: out[names_at:frames_at] = kept.names.reshape(- 2)
  reason: numpy takes any negative size as the one it works out.
- module: rtmschema/codec.py
  line: out[names_at:frames_at] = names.reshape(-1)
  mutant: out[names_at:frames_at] = names.reshape(- 2)
  reason: numpy takes any negative size as the one it works out.
- module: rtmschema/codec.py
  line: '@paused_gc()'
  mutant: ''
  reason: 'PERF: pausing the garbage collector changes no result.'
- module: rtmschema/codec.py
  line: '@paused_gc()'
  mutant: ''
  reason: 'PERF: pausing the garbage collector changes no result.'
- module: rtmschema/checks/checker.py
  line: 'if TYPE_CHECKING:'
  mutant: 'if not TYPE_CHECKING:'
  reason: 'TYPECHECK: what is imported there is named only in annotations, which `from __future__ import
    annotations` never evaluates.'
- module: rtmschema/checks/checker.py
  line: 'for (_, codes), enable in sorted(entries, key=lambda e: (e[0][0], e[1] is False)):'
  mutant: 'for (_, codes), enable in sorted(entries, key=lambda e: (e[0][0], e[ 0] is False)):'
  reason: 'The entries list the ignore selectors after the enabling ones and the sort is stable: by specificity
    alone, ignore still comes last on a tie.'
- module: rtmschema/checks/checker.py
  line: '@paused_gc()'
  mutant: ''
  reason: 'PERF: pausing the garbage collector changes no result.'

- module: rtmschema/walk.py
  line: raise AssertionError(f"{render_path(parts + (n,))} was found incomplete, yet reads")
  mutant: raise AssertionError(f"{render_path(parts - (n,))} was found incomplete, yet reads")
  reason: 'Unreachable: the message of an invariant (the record the data ends in cannot read whole).'
- module: rtmschema/walk.py
  line: 'while need and start < len(view):'
  mutant: 'while need and start <= len(view):'
  reason: 'A chunk starting at the data''s end is empty and finds nothing: one more round changes nothing.'
- module: rtmschema/walk.py
  line: return chain[:n], int(chain[n]) if n < len(chain) else 0
  mutant: return chain[:n], int(chain[n]) if n <= len(chain) else 0
  reason: 'Unreachable: the chain holds count + 1 entries, or one that is none, so n is always less than
    its length.'
- module: rtmschema/walk.py
  line: step *= 2
  mutant: step *= 3
  reason: 'PERF: the chunks the terminator search doubles through; any growth of at least 1 finds the
    same terminators.'
- module: rtmschema/walk.py
  line: step *= 2
  mutant: step *= 1
  reason: 'PERF: the chunks the terminator search doubles through; any growth of at least 1 finds the
    same terminators.'
- module: rtmschema/walk.py
  line: fields.append(_Flat(sc.name, segs, term=raw.term[0]))
  mutant: fields.append(_Flat(sc.name, segs, term=raw.term[ -1]))
  reason: 'A one-byte terminator: [-1] is [0].'
- module: rtmschema/walk.py
  line: return bool(self.records) or dict.__len__(self) > 0
  mutant: return bool(self.records) or dict.__len__(self) > 1
  reason: 'No walk decode keeps holds exactly one place: RTM_MDAT is read only after its 8 bytes matched,
    and the next field''s place is set before it is read.'
- module: rtmschema/walk.py
  line: value, end = number.unpack_from(data, offset)[0], offset + number.size
  mutant: value, end = number.unpack_from(data, offset)[ -1], offset + number.size
  reason: 'A one-value format: [-1] is [0].'
- module: rtmschema/walk.py
  line: _BULK = 64
  mutant: _BULK = 63
  reason: 'BULK: the bulk pass and the Python pass find the same records; only which one takes the last
    64 changes.'
- module: rtmschema/walk.py
  line: padded = np.append(window, np.uint8(0))
  mutant: padded = np.append(window, np.uint8( 1))
  reason: 'The byte read at the window''s end only moves an offset already at it further past: any value
    gives no record there.'
- module: rtmschema/walk.py
  line: return chain[:n], int(chain[n]) if n < len(chain) else 0
  mutant: return chain[:n], int(chain[n]) if n < len(chain) else 1
  reason: 'Unreachable: the chain holds count + 1 entries, or one that is none, so n is always less than
    its length.'
- module: rtmschema/walk.py
  line: return bool(self.records) or dict.__len__(self) > 0
  mutant: return bool(self.records) or dict.__len__(self) >= 0
  reason: 'Places that say they are there when they are not: the lookup that follows finds nothing, as
    without the test.'
- module: rtmschema/walk.py
  line: terms = _find(self.data, term[0], offset, count)
  mutant: terms = _find(self.data, term[ -1], offset, count)
  reason: 'A one-byte terminator: [-1] is [0].'
- module: rtmschema/walk.py
  line: _WINDOW = 1 << 16
  mutant: _WINDOW = 2 << 16
  reason: 'WINDOW: the window''s size; any size of a record or more gives the same records (a record longer
    than it takes the Python step).'
