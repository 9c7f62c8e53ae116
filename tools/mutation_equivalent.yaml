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
# - SIGN: a sign from _ROTATION_SIGNS is 1 or -1: dividing by it is multiplying by it.
# - PLANES: planes of one array all have the same shape; a scratch one is written before it is read.
# - CACHE: the function is pure (its result depends on its arguments alone, and no caller
#   changes what it returns), so its cache, of any size or none, only saves time.
- module: rtmschema/namefields.py
  line: return np.where(zero.any(-1), zero.argmax(-1), NAME_SIZE)
  mutant: return np.where(zero.any(+1), zero.argmax(-1), NAME_SIZE)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/namefields.py
  line: return np.where(zero.any(-1), zero.argmax(-1), NAME_SIZE)
  mutant: return np.where(zero.any(-1), zero.argmax(+1), NAME_SIZE)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(bad.any(-1))[0]:'
  mutant: 'for b in np.nonzero(bad.any(+1))[0]:'
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: 'for i in np.nonzero(same_folded == by_case)[0]:'
  mutant: 'for i in np.nonzero(same_folded == by_case)[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(ctx.header_names[:, 0] == 0)[0]:'
  mutant: 'for b in np.nonzero(ctx.header_names[:, 0] == 0)[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(_padded_bones(ctx, in_header))[0].tolist():'
  mutant: 'for b in np.nonzero(_padded_bones(ctx, in_header))[ -1].tolist():'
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
  line: '@dataclass(frozen=True)'
  mutant: '@dataclass(frozen=False)'
  reason: _Names is made once per file, never assigned to and never hashed.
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
  line: finite = axes.finite[part] = np.isfinite(chunk).all((-1, -2))
  mutant: finite = axes.finite[part] = np.isfinite(chunk).all((-1, +2))
  reason: 'A chunk of the matrices is (f, B, 4, 3): axis +2 is axis -2.'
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
  line: header = np.frombuffer(self.data, layout.HEADER, count=1, offset=at)[0]
  mutant: header = np.frombuffer(self.data, layout.HEADER, count=1, offset=at)[ -1]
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
- module: rtmschema/bmtr/reader.py
  line: return ArraySpan(start, data_at, size - data_at, False, 0)
  mutant: return ArraySpan(start, data_at, size + data_at, False, 0)
  reason: The span _array makes serves only _array_span, which never reads its n_elements.
- module: rtmschema/bmtr/reader.py
  line: 'return self.end, len(self.walk.data) - self.end  # past the last frame: what is left'
  mutant: 'return self.end, len(self.walk.data) + self.end  # past the last frame: what is left'
  reason: span_of cuts the length to the bytes after the start, len(data) - end, which len(data) + end exceeds.
- module: rtmschema/bmtr/reader.py
  line: done = (up_here < 0) | (found >= 0)
  mutant: done = (up_here <= 0) | (found >= 0)
  reason: 'Skeleton orders parents first, so skeleton bone 0 is a root: stopping the climb at it gives found = animated[0] or -1, as climbing past it does.'
- module: rtmschema/bmtr/reader.py
  line: 'if span is not None and parts[2:3] == ("components",) and len(parts) > 3:'
  mutant: 'if span is not None and parts[2:3] == ("components",) and len(parts) >= 3:'
  reason: SPANPATHS (frames[f].components alone, with no bone index, is not one; no rule reports it).
- module: rtmschema/bmtr/reader.py
  line: 'if at > end:'
  mutant: 'if at >= end:'
  reason: TAKE.
- module: rtmschema/bmtr/reader.py
  line: 'if at + f_width > end:'
  mutant: 'if at + f_width >= end:'
  reason: TAKE.
- module: rtmschema/bmtr/reader.py
  line: 'if stop > end:'
  mutant: 'if stop >= end:'
  reason: TAKE.
- module: rtmschema/bmtr/reader.py
  line: trailing=walk.trailing if error is None or isinstance(error, TrailingBytesError) else 0,
  mutant: trailing=walk.trailing if error is not None or isinstance(error, TrailingBytesError) else 0,
  reason: 'walk.trailing is set only at the file''s final Terminated, after which the walk cannot fail: it is non-zero only with the TrailingBytesError read_bmtr then makes, where both conditions hold.'
- module: rtmschema/bmtr/reader.py
  line: trailing=walk.trailing if error is None or isinstance(error, TrailingBytesError) else 0,
  mutant: trailing=walk.trailing if not error is None or isinstance(error, TrailingBytesError) else 0,
  reason: 'walk.trailing is set only at the file''s final Terminated, after which the walk cannot fail: it is non-zero only with the TrailingBytesError read_bmtr then makes, where both conditions hold.'
- module: rtmschema/bmtr/reader.py
  line: break
  mutant: continue
  reason: 'Data (a BmtrPayload) is BmtrArray''s last field: after it there is nothing left to skip.'
- module: rtmschema/bmtr/reader.py
  line: 'version: int = 0'
  mutant: 'version: int = 1'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'version: int = 0'
  mutant: 'version: int = -1'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'always1: int = 0'
  mutant: 'always1: int = 1'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'always1: int = 0'
  mutant: 'always1: int = -1'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'displacement: np.ndarray = field(default_factory=lambda: np.zeros(3, np.float32))'
  mutant: 'displacement: np.ndarray = field(default_factory=lambda: np.zeros( 4, np.float32))'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'displacement: np.ndarray = field(default_factory=lambda: np.zeros(3, np.float32))'
  mutant: 'displacement: np.ndarray = field(default_factory=lambda: np.zeros( 2, np.float32))'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'header_frames: int = 0  # nFrames'
  mutant: 'header_frames: int = 1  # nFrames'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'header_frames: int = 0  # nFrames'
  mutant: 'header_frames: int = -1  # nFrames'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'generally0: int = 0'
  mutant: 'generally0: int = 1'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'generally0: int = 0'
  mutant: 'generally0: int = -1'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'n_bones: int = 0  # the header''s first bone count, nBones'
  mutant: 'n_bones: int = 1  # the header''s first bone count, nBones'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'n_bones: int = 0  # the header''s first bone count, nBones'
  mutant: 'n_bones: int = -1  # the header''s first bone count, nBones'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'times: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))  # (T,)'
  mutant: 'times: np.ndarray = field(default_factory=lambda: np.zeros( 1, np.float32))  # (T,)'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'times: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))  # (T,)'
  mutant: 'times: np.ndarray = field(default_factory=lambda: np.zeros( -1, np.float32))  # (T,)'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'end: int = 0  # offset just after the last frame (or after the last field before the fault)'
  mutant: 'end: int = 1  # offset just after the last frame (or after the last field before the fault)'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: 'end: int = 0  # offset just after the last frame (or after the last field before the fault)'
  mutant: 'end: int = -1  # offset just after the last frame (or after the last field before the fault)'
  reason: DEFAULTS.
- module: rtmschema/bmtr/reader.py
  line: return ArraySpan(start, data_at, size - data_at, False, 0)
  mutant: return ArraySpan(start, data_at, size - data_at, False, 1)
  reason: The span _array makes serves only _array_span, which never reads its n_elements.
- module: rtmschema/bmtr/reader.py
  line: return ArraySpan(start, data_at, size - data_at, False, 0)
  mutant: return ArraySpan(start, data_at, size - data_at, False, -1)
  reason: The span _array makes serves only _array_span, which never reads its n_elements.
- module: rtmschema/bmtr/reader.py
  line: 'if parts[2:3] == ("time",):'
  mutant: 'if parts[2: 4] == ("time",):'
  reason: 'A time is a leaf: no data path goes on after frames[f].time, so parts[2:3] and parts[2:4] are the same slice of every path that names it.'
- module: rtmschema/bmtr/reader.py
  line: 'if span is not None and parts[2:3] == ("components",) and len(parts) > 3:'
  mutant: 'if span is not None and parts[2:3] == ("components",) and len(parts) > 2:'
  reason: SPANPATHS (frames[f].components alone, with no bone index, is not one; no rule reports it).
- module: rtmschema/bmtr/reader.py
  line: 'if span.compressed or parts[4:5] not in (("quaternion",), ("translation",)):'
  mutant: 'if span.compressed or parts[4: 6] not in (("quaternion",), ("translation",)):'
  reason: 'SPANPATHS (quaternion and translation are leaves: nothing follows them).'
- module: rtmschema/bmtr/reader.py
  line: sub, at = TRANSFORM_DTYPE.fields[name][:2]
  mutant: 'sub, at = TRANSFORM_DTYPE.fields[name][: 3]'
  reason: 'A dtype field without a title is (dtype, offset): [:3] is [:2].'
- module: rtmschema/bmtr/reader.py
  line: 'for n in range(len(parts), 0, -1):'
  mutant: 'for n in range(len(parts), -1, -1):'
  reason: 'The walk knows no field at the empty path: trying parts[:0] too raises the KeyError the loop catches, and the KeyError after it is raised as before.'
- module: rtmschema/bmtr/reader.py
  line: return end, 0
  mutant: return end, -1
  reason: 'span_of cuts every length to max(0, ...): -1 is 0.'
- module: rtmschema/bmtr/reader.py
  line: 'if isinstance(rest[0], int):'
  mutant: 'if isinstance(rest[ -1], int):'
  reason: SPANPATHS (rest, what follows the array in the path, is at most one segment).
- module: rtmschema/bmtr/reader.py
  line: return span.data_offset + rest[0] * item, item
  mutant: return span.data_offset + rest[ -1] * item, item
  reason: SPANPATHS (rest, what follows the array in the path, is at most one segment).
- module: rtmschema/bmtr/reader.py
  line: 'if rest[:1] == _PREFIX_FIELDS["Data"]:'
  mutant: 'if rest[: 2] == _PREFIX_FIELDS["Data"]:'
  reason: SPANPATHS.
- module: rtmschema/bmtr/reader.py
  line: count = _prefix(BMTR_VERSIONS[0])[0].format.size
  mutant: count = _prefix(BMTR_VERSIONS[ 1])[0].format.size
  reason: Every version's arrays start with the same 4-byte count, so the count's size is the same from versions 3, 4 and 5.
- module: rtmschema/bmtr/reader.py
  line: count = _prefix(BMTR_VERSIONS[0])[0].format.size
  mutant: count = _prefix(BMTR_VERSIONS[ -1])[0].format.size
  reason: Every version's arrays start with the same 4-byte count, so the count's size is the same from versions 3, 4 and 5.
- module: rtmschema/bmtr/reader.py
  line: count = _prefix(BMTR_VERSIONS[0])[0].format.size
  mutant: count = _prefix(BMTR_VERSIONS[0])[ -1].format.size
  reason: Every version's arrays start with the same 4-byte count, so the count's size is the same from versions 3, 4 and 5.
- module: rtmschema/bmtr/reader.py
  line: 'if rest[:1] == _PREFIX_FIELDS["nElements"]:'
  mutant: 'if rest[: 2] == _PREFIX_FIELDS["nElements"]:'
  reason: SPANPATHS.
- module: rtmschema/bmtr/reader.py
  line: raise self.refuse(what, self.spent, walk.offsets.get(count_at, 0), count_at)
  mutant: raise self.refuse(what, self.spent, walk.offsets.get(count_at, 1), count_at)
  reason: 'check_count runs after its count field is read, so walk.offsets always holds count_at: the default is never used.'
- module: rtmschema/bmtr/reader.py
  line: raise self.refuse(what, self.spent, walk.offsets.get(count_at, 0), count_at)
  mutant: raise self.refuse(what, self.spent, walk.offsets.get(count_at, -1), count_at)
  reason: 'check_count runs after its count field is read, so walk.offsets always holds count_at: the default is never used.'
- module: rtmschema/bmtr/reader.py
  line: n = unpack(data, offset)[0]
  mutant: n = unpack(data, offset)[ -1]
  reason: 'The count''s struct holds one value: [-1] is [0].'
- module: rtmschema/bmtr/reader.py
  line: flag = f_unpack(data, at)[0]
  mutant: flag = f_unpack(data, at)[ -1]
  reason: 'The flag''s struct holds one value: [-1] is [0].'
- module: rtmschema/bmtr/reader.py
  line: end = max(walk.ends.values(), default=0)
  mutant: end = max(walk.ends.values(), default= 1)
  reason: read_bmtr is reached only for data starting with b"BMTR" (rtmschema.decode routes by those 4 bytes), so the signature is always read and walk.ends is never empty.
- module: rtmschema/bmtr/reader.py
  line: end = max(walk.ends.values(), default=0)
  mutant: end = max(walk.ends.values(), default= -1)
  reason: read_bmtr is reached only for data starting with b"BMTR" (rtmschema.decode routes by those 4 bytes), so the signature is always read and walk.ends is never empty.
- module: rtmschema/bmtr/reader.py
  line: mapping = np.asarray(bone_to_skeleton, np.intp).reshape(-1)
  mutant: mapping = np.asarray(bone_to_skeleton, np.intp).reshape(- 2)
  reason: RESHAPE.
- module: rtmschema/bmtr/reader.py
  line: skeleton_parent = np.asarray(parent_indices, np.intp).reshape(-1)
  mutant: skeleton_parent = np.asarray(parent_indices, np.intp).reshape(- 2)
  reason: RESHAPE.
- module: rtmschema/bmtr/reader.py
  line: 'animated = np.full(len(skeleton_parent) + 1, -1, dtype=np.intp)  # the last entry: "none"'
  mutant: 'animated = np.full(len(skeleton_parent) + 2, -1, dtype=np.intp)  # the last entry: "none"'
  reason: 'One more "none" entry at the end, never read: up_here indexes 0 .. len(skeleton_parent) - 1, and -1 (masked by np.where) reads a -1 either way.'
- module: rtmschema/bmtr/reader.py
  line: 'animated = np.full(len(skeleton_parent) + 1, -1, dtype=np.intp)  # the last entry: "none"'
  mutant: 'animated = np.full(len(skeleton_parent) + 0, -1, dtype=np.intp)  # the last entry: "none"'
  reason: The "none" entry is read only where up_here < 0, and np.where masks what it reads there (-1 instead).
- module: rtmschema/bmtr/reader.py
  line: 'animated = np.full(len(skeleton_parent) + 1, -1, dtype=np.intp)  # the last entry: "none"'
  mutant: 'animated = np.full(len(skeleton_parent) + 1, - 2, dtype=np.intp)  # the last entry: "none"'
  reason: animated's fill marks a skeleton bone no animation bone stands for; it is only compared with >= 0 (and never assigned to a parent, which takes found only where found >= 0 or the climb is past the root), so -2 marks it as well as -1.
- module: rtmschema/bmtr/reader.py
  line: 'for _ in range(len(skeleton_parent) + 1):'
  mutant: 'for _ in range(len(skeleton_parent) + 2):'
  reason: 'A skeleton of n bones is at most n - 1 deep and has no cycle (Skeleton orders parents first), so every climb ends within n rounds: the round added is never reached.'
- module: rtmschema/bmtr/reader.py
  line: 'for _ in range(len(skeleton_parent) + 1):'
  mutant: 'for _ in range(len(skeleton_parent) + 0):'
  reason: The climb takes at most n rounds for a skeleton of n bones (a bone n - 1 deep meets the root's -1 in the n-th round), so n rounds are enough and the last of n + 1 is never reached.
- module: rtmschema/bmtr/reader.py
  line: found = np.where(up_here < 0, -1, animated[up_here])
  mutant: found = np.where(up_here < -1, -1, animated[up_here])
  reason: 'Parent indices are -1 for none (Skeleton.parent_indices), and animated''s last entry, which index -1 reads, is -1: found is -1 there either way.'
- module: rtmschema/bmtr/reader.py
  line: done = (up_here < 0) | (found >= 0)
  mutant: done = (up_here < 1) | (found >= 0)
  reason: 'Skeleton orders parents first, so skeleton bone 0 is a root: stopping the climb at it gives found = animated[0] or -1, as climbing past it does.'
- module: rtmschema/bmtr/reader.py
  line: 'if not (parents >= 0).any():'
  mutant: 'if not (parents >= -1).any():'
  reason: 'Without the early return, parents with no parent give no depth, one bound and so no level: [] as the early return gives.'
- module: rtmschema/bmtr/reader.py
  line: 'for _ in range(len(parents) + 1):'
  mutant: 'for _ in range(len(parents) + 2):'
  reason: 'The loop ends by its break for acyclic parents (depth below len(parents)), and animation_parents, the maker of parents, raises on a cycle first: the bound is never reached.'
- module: rtmschema/bmtr/reader.py
  line: 'for _ in range(len(parents) + 1):'
  mutant: 'for _ in range(len(parents) + 0):'
  reason: 'n bones are at most n - 1 deep, which takes n rounds to climb out of (the n-th breaks): the spare round is never reached.'
- module: rtmschema/bmtr/reader.py
  line: depth[below] += 1
  mutant: depth[below] += 2
  reason: Doubling every depth keeps the bones' order by depth; the odd depths become empty levels, which the conversion goes through as no-ops and the writer skips.
- module: rtmschema/bmtr/reader.py
  line: bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial=0)) + 2))
  mutant: bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial= 1)) + 2))
  reason: _depth_levels returns early unless a bone has a parent, so depth.max() is at least 1 and the initial value never counts.
- module: rtmschema/bmtr/reader.py
  line: bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial=0)) + 2))
  mutant: bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial= -1)) + 2))
  reason: _depth_levels returns early unless a bone has a parent, so depth.max() is at least 1 and the initial value never counts.
- module: rtmschema/bmtr/reader.py
  line: bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial=0)) + 2))
  mutant: bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial=0)) + 3))
  reason: One more bound past the deepest level adds an empty level at the end, which the conversion goes through as a no-op and the writer skips.
- module: rtmschema/bmtr/reader.py
  line: '@cache'
  mutant: ''
  reason: '_prefix is a pure function of the version: the cache saves time only.'
- module: rtmschema/bmtr/codec.py
  line: 'def decode(data: bytes, skeleton: SkeletonSpec = None, *, limits: Limits | None = None) -> Decoded:'
  mutant: 'def decode(data: bytes, skeleton: SkeletonSpec = None, /, limits: Limits | None = None) -> Decoded:'
  reason: Its callers, rtmschema.decode and loads, pass data and skeleton by position and limits by name, which both signatures accept.
- module: rtmschema/bmtr/codec.py
  line: 'def loads(data: bytes, skeleton: SkeletonSpec = None, *, limits: Limits | None = None) -> Animation:'
  mutant: 'def loads(data: bytes, skeleton: SkeletonSpec = None, /, limits: Limits | None = None) -> Animation:'
  reason: Its caller, rtmschema.loads, passes data and skeleton by position and limits by name, which both signatures accept.
- module: rtmschema/bmtr/lzo.py
  line: lo, hi = 0, len(ends)
  mutant: lo, hi = 1, len(ends)
  reason: 'Candidate 0 is the end the first try (the same regex from the same start) already found wanting: the search reaches this line only then, and the outcomes are ordered (input overrun before the true end, input not consumed after it), so starting past it finds the same end or the same error.'
- module: rtmschema/checks/report/__init__.py
  line: 'def listed(result: FileResult, show_info: bool = True) -> list[Diagnostic]:'
  mutant: 'def listed(result: FileResult, show_info: bool = False) -> list[Diagnostic]:'
  reason: 'Every caller (summary, text._groups, statistics) passes show_info: the default is never used.'
- module: rtmschema/checks/report/text.py
  line: 'def grouped_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = False) -> list[str]:'
  mutant: 'def grouped_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = True) -> list[str]:'
  reason: 'Its one caller, check''s streamed report (cli/check.py), passes show_info and unsafe_fixes: the defaults are never used.'
- module: rtmschema/checks/report/text.py
  line: width = max((len(g.first.where) for g, _, _ in groups), default=0)
  mutant: width = max((len(g.first.where) for g, _, _ in groups), default= 1)
  reason: 'width only pads the findings'' lines: with no group (the default''s case) there is none to pad.'
- module: rtmschema/checks/report/text.py
  line: 'def fix_lines(results: Sequence[FileResult], unsafe_fixes: bool = False) -> list[str]:'
  mutant: 'def fix_lines(results: Sequence[FileResult], unsafe_fixes: bool = True) -> list[str]:'
  reason: 'Both callers, render and check''s report (cli/check.py), pass unsafe_fixes: the default is never used.'
- module: rtmschema/checks/report/text.py
  line: 'def text_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = False) -> list[str]:'
  mutant: 'def text_lines(result: FileResult, show_info: bool = False, unsafe_fixes: bool = False) -> list[str]:'
  reason: 'Both callers, render and check''s streamed report (cli/check.py), pass show_info and unsafe_fixes: the defaults are never used.'
- module: rtmschema/checks/report/text.py
  line: 'def grouped_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = False) -> list[str]:'
  mutant: 'def grouped_lines(result: FileResult, show_info: bool = False, unsafe_fixes: bool = False) -> list[str]:'
  reason: 'Its one caller, check''s streamed report (cli/check.py), passes show_info and unsafe_fixes: the defaults are never used.'
- module: rtmschema/checks/report/text.py
  line: 'def summary_line(results: Sequence[FileResult], show_info: bool = True) -> str:'
  mutant: 'def summary_line(results: Sequence[FileResult], show_info: bool = False) -> str:'
  reason: 'Both callers, render and check''s report (cli/check.py), pass show_info: the default is never used.'
- module: rtmschema/checks/report/text.py
  line: 'def text_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = False) -> list[str]:'
  mutant: 'def text_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = True) -> list[str]:'
  reason: 'Both callers, render and check''s streamed report (cli/check.py), pass show_info and unsafe_fixes: the defaults are never used.'
- module: rtmschema/checks/report/text.py
  line: noted = noted or fault
  mutant: noted = noted and fault
  reason: 'Only RTM002 explains other findings (the schema''s explains), and a file has at most one RTM002, its one decode fault: there is never a second explaining group for noted to hold back.'
- module: rtmschema/checks/report/text.py
  line: width = max((len(g.first.where) for g, _, _ in groups), default=0)
  mutant: width = max((len(g.first.where) for g, _, _ in groups), default= -1)
  reason: 'width only pads the findings'' lines: with no group (the default''s case) there is none to pad.'
- module: rtmschema/checks/report/statistics.py
  line: width = max((len(str(r["count"])) for r in rows), default=1)
  mutant: width = max((len(str(r["count"])) for r in rows), default= 2)
  reason: 'The default counts only for no rows, and then there is no line to pad: the text is empty.'
- module: rtmschema/checks/report/statistics.py
  line: width = max((len(str(r["count"])) for r in rows), default=1)
  mutant: width = max((len(str(r["count"])) for r in rows), default= 0)
  reason: 'The default counts only for no rows, and then there is no line to pad: the text is empty.'
- module: rtmschema/checks/report/statistics.py
  line: sev_w = max((len(r["severity"]) for r in rows), default=0)
  mutant: sev_w = max((len(r["severity"]) for r in rows), default= 1)
  reason: 'The default counts only for no rows, and then there is no line to pad: the text is empty.'
- module: rtmschema/checks/report/statistics.py
  line: sev_w = max((len(r["severity"]) for r in rows), default=0)
  mutant: sev_w = max((len(r["severity"]) for r in rows), default= -1)
  reason: 'The default counts only for no rows, and then there is no line to pad: the text is empty.'
- module: rtmschema/checks/report/statistics.py
  line: 'def statistics(results: Sequence[FileResult], show_info: bool = True) -> list[dict[str, Any]]:'
  mutant: 'def statistics(results: Sequence[FileResult], show_info: bool = False) -> list[dict[str, Any]]:'
  reason: 'Its one caller, check''s report (cli/check.py), passes show_info: the default is never used.'
- module: rtmschema/layout.py
  line: break
  mutant: continue
  reason: 'Every field of RtmFile after the first one a count sizes (BoneNames) cannot be sized either (Frames, the Terminated end): going on past it adds none.'
- module: rtmschema/layout.py
  line: '@lru_cache(maxsize=256)'
  mutant: '@lru_cache(maxsize= 257)'
  reason: CACHE.
- module: rtmschema/layout.py
  line: '@lru_cache(maxsize=256)'
  mutant: '@lru_cache(maxsize= 255)'
  reason: CACHE.
- module: rtmschema/layout.py
  line: count = dtype.shape[0]
  mutant: count = dtype.shape[ -1]
  reason: 'Every array dtype here has one dimension (an Array of the grammar is one count; numpy keeps a nested one as its subdtype): shape[-1] is shape[0].'
- module: rtmschema/layout.py
  line: '@lru_cache(maxsize=64)'
  mutant: ''
  reason: CACHE.
- module: rtmschema/layout.py
  line: '@lru_cache(maxsize=256)'
  mutant: ''
  reason: CACHE.
- module: rtmschema/checks/rules/base.py
  line: 'if TYPE_CHECKING:'
  mutant: 'if not TYPE_CHECKING:'
  reason: Animation and Skeleton are named here only in annotations, which (from __future__ import annotations) are never evaluated; importing them at run time as well changes nothing (the package has imported both before any rule runs).
- module: rtmschema/checks/rules/base.py
  line: 'memo: dict[str, Any] = field(default_factory=dict, compare=False)'
  mutant: 'memo: dict[str, Any] = field(default_factory=dict, compare=True)'
  reason: Nothing compares two Contexts (one is made per file and handed to the rules), so what == would compare does not matter.
- module: rtmschema/checks/rules/base.py
  line: step = max(1, CHUNK // max(n_bones, 1))
  mutant: step = max( 2, CHUNK // max(n_bones, 1))
  reason: Only files of more than CHUNK // 2 bones differ (pieces of two frames instead of one), and the per-frame analyses give the same for any piece size.
- module: rtmschema/bmtr/lzo.py
  line: 'if not size or out[-1] == 0:'
  mutant: 'if not not size or out[-1] == 0:'
  reason: 'For size > 0 the mutant only runs _check_not_short on every stream found, which refuses only a short stream, whose output ends in a padding 0 that the original tests for too; size 0 never gets here: a stream of no output is its end instruction alone, which the first try finds.'
- module: rtmschema/checks/diagnostics.py
  line: 'def fixable(self, unsafe_fixes: bool = False) -> bool:'
  mutant: 'def fixable(self, unsafe_fixes: bool = True) -> bool:'
  reason: 'Every caller (text.py, fixing.py) passes unsafe_fixes: the default is never used.'
- module: rtmschema/fileio.py
  line: CHUNK = 1024**2
  mutant: CHUNK = 1024** 3
  reason: 'CHUNK only sizes the reads of a stream: the bytes read, and where the limit refuses them, are the same for any piece size.'
- module: rtmschema/fileio.py
  line: CHUNK = 1024**2
  mutant: CHUNK = 1024** 1
  reason: 'CHUNK only sizes the reads of a stream: the bytes read, and where the limit refuses them, are the same for any piece size.'
- module: rtmschema/fileio.py
  line: 'def __init__(self, message: str, *, size: int | None, limit: int) -> None:'
  mutant: 'def __init__(self, message: str, /, size: int | None, limit: int) -> None:'
  reason: Its one maker, _too_large, passes size and limit by name, which both signatures accept.
- module: rtmschema/decoded.py
  line: 'if at is not None and at >= self.size:'
  mutant: 'if at is not None and at > self.size:'
  reason: 'At at == size the field''s end is cut to size, so the rest from at is max(0, size - size) = 0, as the early return gives; the early return only spares the lookup (faults at the end name fields the walk or the layout knows: cut MDAT fields, a cut frame, checked for each).'
- module: rtmschema/fileio.py
  line: piece = f.read(min(CHUNK, limit + 1 - have))
  mutant: piece = f.read(min(CHUNK, limit + 2 - have))
  reason: The read asks one byte more than it needs to see the limit passed; the outcome is the same (refused exactly when more than limit bytes come), only the most held is one byte more.
- module: rtmschema/fileio.py
  line: CHUNK = 1024**2
  mutant: CHUNK = 1024*2
  reason: 'CHUNK only sizes the reads of a stream: the bytes read, and where the limit refuses them, are the same for any piece size.'
- module: rtmschema/fileio.py
  line: CHUNK = 1024**2
  mutant: CHUNK = 1025**2
  reason: 'CHUNK only sizes the reads of a stream: the bytes read, and where the limit refuses them, are the same for any piece size.'
- module: rtmschema/fileio.py
  line: CHUNK = 1024**2
  mutant: CHUNK = 1023**2
  reason: 'CHUNK only sizes the reads of a stream: the bytes read, and where the limit refuses them, are the same for any piece size.'
- module: rtmschema/fileio.py
  line: piece = f.read(min(CHUNK, limit + 1 - have))
  mutant: piece = f.read(min(CHUNK, limit + 1 + have))
  reason: The reads ask more than they need to see the limit passed (at most CHUNK a piece, as before); the outcome is the same (refused exactly when more than limit bytes come), only the most held grows, by less than a piece.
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
- module: rtmschema/bmtr/reader.py
  line: 'rotation = np.empty((9, q[..., 0].size), np.float32)'
  mutant: 'rotation = np.empty((9, q[..., 1].size), np.float32)'
  reason: 'PLANES: each of the four components of q has the same size.'
- module: rtmschema/bmtr/reader.py
  line: 'rotation = np.empty((9, q[..., 0].size), np.float32)'
  mutant: 'rotation = np.empty((9, q[..., -1].size), np.float32)'
  reason: 'PLANES: each of the four components of q has the same size.'
- module: rtmschema/bmtr/reader.py
  line: _rotation_planes(q.reshape(-1, 4).T, rotation)
  mutant: _rotation_planes(q.reshape(- 2, 4).T, rotation)
  reason: RESHAPE.
- module: rtmschema/bmtr/reader.py
  line: _rotation_planes(bmtr.quaternions.transpose(2, 1, 0).take(order, axis=1).reshape(4, -1),
  mutant: _rotation_planes(bmtr.quaternions.transpose(2, 1, 0).take(order, axis=1).reshape(4, - 2),
  reason: RESHAPE.
- module: rtmschema/bmtr/reader.py
  line: 'm[:3].reshape(9, -1))'
  mutant: 'm[:3].reshape(9, - 2))'
  reason: RESHAPE.
- module: rtmschema/checks/rules/names.py
  line: 'for k in range(2, words.shape[-1]):'
  mutant: 'for k in range( 1, words.shape[-1]):'
  reason: out starts as words 0 and 1 ORed; OR-ing word 1 into it again changes no bit.
- module: rtmschema/checks/rules/names.py
  line: 'fields = frames.view(f"V{NAME_SIZE}")[..., 0]  # (F, B): each field one opaque item'
  mutant: 'fields = frames.view(f"V{NAME_SIZE}")[..., -1]  # (F, B): each field one opaque item'
  reason: viewing 32 bytes as one V32 item leaves a last axis of length 1, whose index 0 is its index -1.
- module: rtmschema/namefields.py
  line: return np.where(COLUMNS < length[..., None], fields, 0).astype(np.uint8, copy=False)
  mutant: return np.where(COLUMNS <= length[..., None], fields, 0).astype(np.uint8, copy=False)
  reason: NUL (names_only then keeps the NUL itself, which is 0 anyway).
- module: rtmschema/namefields.py
  line: return np.where(COLUMNS > length[..., None], fields, 0).astype(np.uint8, copy=False)
  mutant: return np.where(COLUMNS >= length[..., None], fields, 0).astype(np.uint8, copy=False)
  reason: NUL.
- module: rtmschema/namefields.py
  line: return np.where(COLUMNS < length[..., None], fields, 0).astype(np.uint8, copy=False)
  mutant: return np.where(COLUMNS < length[..., None], fields, 0).astype(np.uint8, copy=True)
  reason: np.where makes a new uint8 array that nothing else holds; a copy of it (copy=True) is the same values.
- module: rtmschema/namefields.py
  line: return np.where(COLUMNS > length[..., None], fields, 0).astype(np.uint8, copy=False)
  mutant: return np.where(COLUMNS > length[..., None], fields, 0).astype(np.uint8, copy=True)
  reason: np.where makes a new uint8 array that nothing else holds; a copy of it (copy=True) is the same values.
- module: rtmschema/namefields.py
  line: return field.tobytes().split(b"\0", 1)[0].decode(ENCODING)
  mutant: return field.tobytes().split(b"\0", 2)[0].decode(ENCODING)
  reason: The first part of a split is the same for any split count from 1.
- module: rtmschema/checks/rules/names.py
  line: padded[differs] = (namefields.padding(odd, odd_lengths) != 0).any(-1)
  mutant: padded[differs] = (namefields.padding(odd, odd_lengths) != 0).any(+1)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: same_folded = (namefields.folded(names.frame_keys) == namefields.folded(names.keys[b])).all(-1)
  mutant: same_folded = (namefields.folded(names.frame_keys) == namefields.folded(names.keys[b])).all(+1)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: return (namefields.padding(ctx.header_names, _names(ctx).lengths) != 0).any(-1)
  mutant: return (namefields.padding(ctx.header_names, _names(ctx).lengths) != 0).any(+1)
  reason: AXIS (every array here is (n, 32) name fields).
- module: rtmschema/checks/rules/names.py
  line: 'for b in np.nonzero(namefields.lengths(ctx.header_names) == NAME_SIZE)[0]:'
  mutant: 'for b in np.nonzero(namefields.lengths(ctx.header_names) == NAME_SIZE)[ -1]:'
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: return words[..., 0] != 0
  mutant: return words[..., -1] != 0
  reason: Only where the last axis has one word (the line above tests it), so word 0 is word -1.
- module: rtmschema/checks/rules/names.py
  line: some = np.nonzero(~padded.all(0))[0]
  mutant: some = np.nonzero(~padded.all(0))[ -1]
  reason: NONZERO.
- module: rtmschema/checks/rules/names.py
  line: late = some[in_frames[some] > 0]
  mutant: late = some[in_frames[some] >= 0]
  reason: A bone with no padded frame then gets first frame 0 (argmax of a column of False), which is read only for a bone with padded frames and no padded header field; such a bone is in late either way.
- module: rtmschema/checks/rules/names.py
  line: late = some[in_frames[some] > 0]
  mutant: late = some[in_frames[some] > -1]
  reason: As '>= 0' (counts are never negative).
- module: rtmschema/bmtr/reader.py
  line: terms = np.empty((len(_TERMS) + 1, q.shape[1]), np.float32)
  mutant: terms = np.empty((len(_TERMS) + 2, q.shape[1]), np.float32)
  reason: A row more that nothing reads (the product's row is the last, terms[-1], either way).
- module: rtmschema/bmtr/reader.py
  line: terms = np.empty((len(_TERMS) + 1, q.shape[1]), np.float32)
  mutant: terms = np.empty((len(_TERMS) + 0, q.shape[1]), np.float32)
  reason: 'The product''s row is then the last term''s own: every other term is made from it before the last, and the last is made last, from it in place (the product of its pair is in that row already, or made there first); the sums read the terms only after.'
- module: rtmschema/bmtr/reader.py
  line: '@lru_cache(maxsize=32)'
  mutant: '@lru_cache(maxsize= 33)'
  reason: CACHE.
- module: rtmschema/bmtr/reader.py
  line: '@lru_cache(maxsize=32)'
  mutant: '@lru_cache(maxsize= 31)'
  reason: CACHE.
- module: rtmschema/bmtr/reader.py
  line: np.asarray(bone_to_skeleton, np.intp).reshape(-1).tobytes(),
  mutant: np.asarray(bone_to_skeleton, np.intp).reshape(- 2).tobytes(),
  reason: RESHAPE.
- module: rtmschema/bmtr/reader.py
  line: np.asarray(parent_indices, np.intp).reshape(-1).tobytes())
  mutant: np.asarray(parent_indices, np.intp).reshape(- 2).tobytes())
  reason: RESHAPE.
- module: rtmschema/bmtr/reader.py
  line: cells = [tuple((a, b, c * _ROTATION_SIGNS[i, j]) for c, a, b in cell)
  mutant: cells = [tuple((a, b, c / _ROTATION_SIGNS[i, j]) for c, a, b in cell)
  reason: SIGN.
- module: rtmschema/bmtr/reader.py
  line: product, last = terms[-1], None
  mutant: product, last = terms[- 2], None
  reason: 'The product''s row is then the last term''s own (terms[-2] of the rows, one more than the terms): as the + 0 mutant of the line before, every other term is made from it before the last, and the last from it in place.'
