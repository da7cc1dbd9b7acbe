"""Reading mesh files: numpy readers for STL, trimesh for OBJ, PLY and OFF.

Every reader checks the raw coordinates for NaN and infinities before anything else
(trimesh drops such vertices silently, with the faces around them), and says plainly when a
file is empty, truncated or not what its extension claims.

STL is read without trimesh (and so without importing scipy): a binary STL is one
``np.frombuffer`` over its 50-byte records (the file mapped into memory, not copied); in an
ASCII STL, each ``solid`` block becomes one part. A block written one keyword to a line
has its ``vertex`` lines welded on their text and only the distinct ones parsed, by one
``np.fromstring``; any other is read by a regular expression over its ``vertex`` lines,
each the keyword and exactly three numbers (a bad line is named).
Triangle soups are welded on the bit patterns of their coordinates (float32 for binary,
float64 for ASCII).
"""
from __future__ import annotations

import os
import re

import numpy as np

from ..errors import TrihydroError, require
from ..geometry.topology import group_rows

#: One binary STL triangle record: normal, three vertices, attribute byte count.
STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("vertices", "<f4", (3, 3)),
                       ("attr", "<u2")])
assert STL_RECORD.itemsize == 50

# The careful path reads the keywords in any case (SOLID, FACET NORMAL, VERTEX, as some
# exporters write them); the line reader (_ascii_lines) takes the lower-case layout only.
# A vertex: the keyword and exactly three words, then the end of its line or the next
# keyword (a facet written on one line); every vertex keyword must begin one.
_VERTEX = re.compile(rb"(?<!\S)vertex[ \t]+(\S+)[ \t]+(\S+)[ \t]+(\S+)"
                     rb"(?=[ \t]*(?:\r?\n|\r|\Z)|[ \t]+(?:vertex|endloop)(?!\S))", re.I)
_VERTEX_KEY = re.compile(rb"(?<!\S)vertex(?!\S)", re.I)
#: A number as an STL writes it: decimal, with an optional exponent (nan and inf too, for
#: the finite check to name); not 1_0, 0x10 or 1e, which float() would take or half take.
_NUMBER = re.compile(rb"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)",
                     re.I)
_FACET = re.compile(rb"^[ \t]*facet\b", re.M | re.I)
_ENDSOLID = re.compile(rb"endsolid", re.I)
#: The UTF-8 byte-order mark that Windows tools put before an ASCII STL's 'solid'.
_BOM = b"\xef\xbb\xbf"


def read_stl(path):
    """Read an STL file (binary or ASCII).

    Parameters
    ----------
    path : str

    Returns
    -------
    list of (name, vertices, faces)
        One part per ``solid`` block of an ASCII file, one for a binary file; vertices
        (N, 3) float64 as in the file (welded where bitwise equal), faces (T, 3) int64.
    """
    name = os.path.splitext(os.path.basename(path))[0]
    with open(path, "rb") as fh:
        size = os.fstat(fh.fileno()).st_size
        head = fh.read(84)
        if len(head) == 84:
            n = int(np.frombuffer(head, "<u4", 1, 80)[0])
            if n and size == 84 + 50 * n:
                return [(name,) + _binary_mapped(path, fh, n)]
        fh.seek(0)
        data = fh.read()
    if len(data) < 1024 and not data.strip():
        raise TrihydroError("%s: empty or truncated file (%d bytes)" % (path, len(data)))
    if len(data) >= 84:
        n = int(np.frombuffer(data, "<u4", 1, 80)[0])
        if len(data) == 84 + 50 * n:
            return [(name,) + _binary(path, data, n)]
    if data[:3] == _BOM:
        data = data[3:]
    head = data[:1024].lstrip()
    if head[:5].lower() == b"solid" and b"\0" not in head:
        return _ascii(path, data, name)
    if len(data) < 84:
        raise TrihydroError("%s: empty or truncated file (%d bytes: a binary STL has an "
                            "84-byte header, an ASCII STL starts with 'solid')"
                            % (path, len(data)))
    raise TrihydroError(
        "%s: not a valid STL file: not ASCII (it does not start with 'solid') and not binary "
        "(its header says %d triangles, which take %d bytes, but the file has %d)%s"
        % (path, n, 84 + 50 * n, len(data),
           "; it looks truncated" if len(data) < 84 + 50 * n else ""))


def _binary_mapped(path, fh, n):
    """:func:`_binary` on the file mapped into memory: the records are read where the
    page cache holds them (no copy of the file first); the weld copies what it keeps."""
    import mmap
    try:
        mm = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
    except (OSError, ValueError):
        fh.seek(0)
        return _binary(path, fh.read(), n)
    try:
        return _binary(path, mm, n)
    finally:
        try:
            mm.close()
        except BufferError:         # a view held by an error's traceback: closed with it
            pass


def _binary(path, data, n):
    if n == 0:
        raise TrihydroError("%s: empty or truncated file (a binary STL with no triangles)"
                            % path)
    rec = np.frombuffer(data, STL_RECORD, n, 84)
    raw = rec["vertices"]                   # (n, 3, 3), a view into the records
    if not np.isfinite(raw).all():
        _check_finite(path, raw.reshape(-1, 3), "triangle", 3)
    return _weld32(raw)


def _find_endsolid(data, pos):
    """Where the next ``endsolid`` starts (any case; -1 if none): the lower-case word by
    ``bytes.find``, the regular expression only for a file without it."""
    end = data.find(b"endsolid", pos)
    if end < 0:
        m = _ENDSOLID.search(data, pos)
        end = m.start() if m is not None else -1
    return end


def _solids(data):
    """(start, name) of each ``solid`` block: the start of the file and after each endsolid."""
    out = []
    pos = 0
    while pos < len(data):
        nl = data.find(b"\n", pos)
        first = data[pos:nl if nl >= 0 else len(data)].strip()
        if first[:5].lower() == b"solid":
            out.append((pos, first[5:].decode("latin-1").strip()))
        end = _find_endsolid(data, pos)
        if end < 0:
            break
        nl = data.find(b"\n", end)
        if nl < 0:
            break
        pos = nl + 1
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
    return out or [(0, "")]


def _ascii(path, data, name):
    starts = _solids(data)
    parts = []
    for k, (pos, sname) in enumerate(starts):
        end = starts[k + 1][0] if k + 1 < len(starts) else len(data)
        block = data[pos:end]
        label = sname or (name if len(starts) == 1 else "%s %d" % (name, k))
        found = _facets(block)
        welded = _ascii_lines(found) if found else None
        if welded is not None:
            parts.append((label,) + welded)
            continue
        found = list(_VERTEX.finditer(block))
        keys = [m.start() for m in _VERTEX_KEY.finditer(block)]
        line0 = data[:pos].count(b"\n") + 1
        if len(found) != len(keys):
            at = sorted(set(keys) - {m.start() for m in found})[0]
            raise TrihydroError("%s: line %d: a vertex line must hold the keyword and three "
                                "numbers, on one line" % (path, line0 + block.count(b"\n", 0, at)))
        for m in found:
            for g in (1, 2, 3):
                if not _NUMBER.fullmatch(m.group(g)):
                    raise TrihydroError("%s: line %d: %r is not a number (in a vertex line)"
                                        % (path, line0 + block.count(b"\n", 0, m.start(g)),
                                           m.group(g).decode("latin-1")))
        nums = [m.groups() for m in found]
        nfacet = len(_FACET.findall(block))
        if not nums:
            if len(starts) == 1:
                raise TrihydroError("%s: empty or truncated file (an ASCII STL with no "
                                    "vertex lines)" % path)
            continue
        if len(nums) % 3 or (nfacet and nfacet * 3 != len(nums)):
            raise TrihydroError(
                "%s: corrupt ASCII STL%s: %d vertex lines for %d facets (3 each); the file may "
                "be truncated" % (path, ' (solid "%s")' % sname if sname else "", len(nums),
                                  nfacet))
        raw = np.array(nums, dtype=np.bytes_).astype(np.float64)
        _check_finite(path, raw, "triangle", 3)
        # ASCII numbers are decimal: weld on the float64 values as written.
        v, f = _weld64(raw)
        parts.append((label, v, f.reshape(-1, 3)))
    if not parts:
        raise TrihydroError("%s: empty or truncated file (no facets)" % path)
    if data.rfind(b"endsolid") < 0 and _ENDSOLID.search(data) is None:
        raise TrihydroError("%s: truncated ASCII STL (no 'endsolid' line)" % path)
    return parts


#: Bytes that are not ASCII letters (deleted to leave the letters of a block).
_NOT_LETTERS = bytes(c for c in range(256) if not chr(c).isascii() or not chr(c).isalpha())
#: The letters of one facet with the e's left out ("facet normal", "outer loop", "vertex"
#: three times, "endloop", "endfacet").
_FACET_LETTERS = b"factnormaloutrloopvrtxvrtxvrtxndloopndfact"


def _facets(block):
    """(body, number of facets) of one ``solid`` block whose letters, the e's
    left out, spell ``facet normal``, ``outer loop``, ``vertex`` three times, ``endloop``,
    ``endfacet`` for each facet, in that order (the body is the text between the solid
    line and ``endsolid``); else None."""
    nl = block.find(b"\n")
    stop = block.rfind(b"endsolid")
    if nl < 0 or stop < nl:
        return None
    body = block[nl + 1:stop]
    plain = body.translate(None, _NOT_LETTERS).translate(None, b"eE")
    nfacet = len(plain) // len(_FACET_LETTERS)
    if not nfacet or plain != _FACET_LETTERS * nfacet:
        return None
    return body, nfacet


#: Bytes of a vertex line: its keyword, numbers and blanks.
_VERTEX_TEXT = np.zeros(256, bool)
_VERTEX_TEXT[np.frombuffer(b"vertx0123456789+-.eE \t\r\n", np.uint8)] = True
_BLANK = np.zeros(256, bool)
_BLANK[np.frombuffer(b" \t\r\n", np.uint8)] = True
_VERTEX_WORD = np.frombuffer(b"vertex", np.uint8)


def _ascii_lines(found):
    """The welded vertices (N, 3) and faces (F, 3) of a block laid out one keyword to a
    line (seven lines a facet, as exporters write it), or None.

    The three ``vertex`` lines of each facet are taken from their places in the list of
    lines and welded on their text first (a vertex is written about six times, each time
    alike), so only the distinct lines are parsed (``np.fromstring``) and then welded on
    their values (:func:`_weld64`): the same vertices and faces, in the same order, as
    parsing every line. Checked: the keyword sequence (:func:`_facets`); each taken line
    is four words, ``vertex`` and three numbers (the keyword sequence leaves no other
    ``vertex`` in it); every number is read to its end and is finite (numpy 2 raises at a
    bad number; numpy 1 stops there with a warning, so a line ``0 0 0`` is parsed after
    the last, which a bad last number would leave unread). The facet normals are not
    read, as on the careful path. ``found`` is :func:`_facets` of the block. Anything
    else returns None, for the careful path.
    """
    body, nfacet = found
    lines = body.split(b"\n")
    if len(lines) != 7 * nfacet + 1 or lines[-1].strip():
        return None
    corners = [b""] * (3 * nfacet)
    corners[0::3], corners[1::3], corners[2::3] = lines[2::7], lines[3::7], lines[4::7]
    del lines
    distinct = dict.fromkeys(corners)           # first-use order
    n = len(distinct)
    distinct = dict(zip(distinct, range(n)))
    ids = np.fromiter(map(distinct.__getitem__, corners), np.int64, len(corners))
    del corners
    text = b"\n".join(distinct)
    u = np.frombuffer(text, np.uint8)
    if not _VERTEX_TEXT[u].all():
        return None
    blank = _BLANK[u]
    words = np.flatnonzero(~blank[1:] & blank[:-1]) + 1
    if not blank[0]:
        words = np.concatenate([[0], words])
    if len(words) != 4 * n or not (np.bincount(
            np.searchsorted(np.flatnonzero(u == 10), words), minlength=n) == 4).all():
        return None
    first = words[0::4]                         # each line's first word: "vertex" and a blank
    if first[-1] + 6 >= len(u) or not _BLANK[u[first + 6]].all() \
            or not (u[first[:, None] + np.arange(6)] == _VERTEX_WORD).all():
        return None
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            nums = np.fromstring(text.replace(b"vertex", b"      ") + b"\n0 0 0",
                                 dtype=np.float64, sep=" ")
        except ValueError:
            return None
    if len(nums) != 3 * n + 3:
        return None
    nums = nums[:-3].reshape(-1, 3)
    if not np.isfinite(nums).all():
        return None                         # the careful path names the first
    v, fu = _weld64(nums)
    return v, fu[ids].reshape(-1, 3)


def _first_bad_number(nums):
    for row in nums:
        for x in row:
            try:
                float(x)
            except ValueError:
                return x
    return b"?"


def _check_finite(path, raw, what, per):
    if np.isfinite(raw).all():                      # the common case, in one pass
        return
    ok = np.isfinite(raw).all(axis=1)
    if not ok.all():
        i = int(np.nonzero(~ok)[0][0])
        at = ("%s %d, vertex %d" % (what, i // per, i % per)) if per > 1 else "%s %d" % (what, i)
        raise TrihydroError("%s: %d vertices have NaN or infinite coordinates (first: %s = %s)"
                            % (path, int((~ok).sum()), at, [float(x) for x in raw[i]]))


def _weld32(raw):
    """Weld float32 vertices on their bit patterns; returns float64 vertices and faces.

    ``raw`` is (T, 3, 3), the triangles' corners (a strided view of the records will
    do). The three 32-bit patterns (−0.0 made +0.0) go into two 64-bit words per vertex,
    so the grouping hashes and compares two columns, not three.
    """
    n = 3 * len(raw)
    words = np.zeros((n, 4), np.float32)
    np.add(raw, np.float32(0.0), out=words.reshape(-1, 3, 4)[:, :, :3])   # −0.0 -> +0.0
    bits = words.view(np.uint64)                        # (n, 2)
    v, f = _weld_bits(words[:, :3], bits)
    return v, f.reshape(-1, 3)


def _weld64(raw):
    """Weld float64 vertices (n, 3) on their bit patterns (−0.0 made +0.0); returns the
    vertices and each row's vertex number, shape (n,)."""
    raw = raw + 0.0
    bits = np.ascontiguousarray(raw).view(np.uint64)
    return _weld_bits(raw, bits)


def _weld_bits(raw, bits):
    order, starts, _ = group_rows(bits, need_gid=False)
    first = order[starts[:-1]]                      # each group's first use
    # Number the vertices by first use, so the welded mesh keeps the file's order.
    srt = np.sort(first)
    rank = np.empty(len(raw), np.int64)             # read at the first uses only
    rank[srt] = np.arange(len(srt))
    v = np.take(raw, srt, axis=0).astype(np.float64)
    # Each corner of the soup gets its group's number (scattered back through order).
    f = np.empty(len(raw), np.int64)
    f[order] = np.repeat(rank[first], np.diff(starts))
    return v, f


def read_with_trimesh(path):
    """OBJ, PLY, OFF through trimesh (not processed, so nothing is dropped), then checked.

    Returns
    -------
    list of (name, vertices, faces)
    """
    ext = os.path.splitext(path)[1].lower()
    kind = ext.lstrip(".").upper()
    with open(path, "rb") as fh:
        head = fh.read(65536)
    if not head.strip():
        raise TrihydroError("%s: empty or truncated file (%d bytes)"
                            % (path, os.path.getsize(path)))
    if ext in (".obj", ".off"):
        try:
            head.decode("utf-8")
        except UnicodeDecodeError as exc:
            if exc.start < len(head) - 4:             # not just a cut multi-byte character
                raise TrihydroError("%s: not a valid %s file (%s is a text format; byte %d "
                                    "is not text)" % (path, kind, kind, exc.start))
        if ext == ".off" and not head.lstrip()[:4].upper().endswith(b"OFF") \
                and not head.lstrip()[:3].upper() == b"OFF":
            raise TrihydroError("%s: not a valid OFF file (it does not start with 'OFF')"
                                % path)
        _check_text_vertices(path, ext)
    trimesh = require("trimesh", "reading %s" % (ext or "a mesh file"))

    name = os.path.splitext(os.path.basename(path))[0]
    try:
        # Every `o` object of an OBJ is a component (trimesh merges them otherwise).
        extra = {"split_objects": True} if ext == ".obj" else {}
        loaded = trimesh.load(path, force=None, process=False, **extra)
    except (ImportError, UnicodeDecodeError):
        raise TrihydroError("%s: not a valid %s file (it is not text that trimesh can read)"
                            % (path, kind))
    except Exception as exc:  # trimesh raises many kinds on corrupt files
        raise TrihydroError("%s: cannot read the file as %s (%s)" % (path, kind, exc))
    if isinstance(loaded, trimesh.Scene):
        items = []
        for node in loaded.graph.nodes_geometry:
            tf, gname = loaded.graph[node]
            g = loaded.geometry[gname]
            if isinstance(g, trimesh.Trimesh):
                items.append((str(node), g, tf))
        if not items:
            items = [(n, g, None) for n, g in loaded.geometry.items()
                     if isinstance(g, trimesh.Trimesh)]
        if ext == ".obj":
            items.sort(key=lambda it: _obj_order(path).get(it[0], len(items)))
    elif isinstance(loaded, trimesh.Trimesh):
        items = [(name, loaded, None)]
    else:
        raise TrihydroError("%s: the file holds no triangle mesh (found %s)"
                            % (path, type(loaded).__name__))
    parts = []
    for cname, mesh, tf in items:
        v = np.asarray(mesh.vertices, dtype=np.float64)
        f = np.asarray(mesh.faces)
        _check_finite(path, v.reshape(-1, 3), "vertex row", 1)
        if len(f) == 0:
            raise TrihydroError('%s: component "%s": the mesh has no triangles (empty or '
                                'truncated file?)' % (path, cname))
        if tf is not None and not np.allclose(tf, np.eye(4)):
            v = v @ tf[:3, :3].T + tf[:3, 3]
        parts.append((cname, v, f))
    if not parts:
        raise TrihydroError("%s: empty or truncated file (no triangles)" % path)
    return parts


def _obj_order(path):
    """{object name: its place} of the `o` lines of an OBJ, in the file's order."""
    with open(path, "rb") as fh:
        names = re.findall(rb"^[ \t]*o[ \t]+([^\r\n]*?)[ \t]*$", fh.read(), re.M)
    out = {}
    for n in names:
        out.setdefault(n.decode("utf-8", "replace"), len(out))
    return out


_OBJ_V = re.compile(rb"^[ \t]*v[ \t]+(\S+)[ \t]+(\S+)[ \t]+(\S+)", re.M)


def _check_text_vertices(path, ext):
    """NaN and infinities in the vertex lines of an OBJ or OFF, before trimesh sees them."""
    with open(path, "rb") as fh:
        data = fh.read()
    if ext == ".obj":
        rows = _OBJ_V.findall(data)
    else:
        body = re.sub(rb"#[^\n]*", b"", data).split()
        if body and body[0].upper().endswith(b"OFF"):
            body = body[1:]
        try:
            nv = int(body[0])
        except (IndexError, ValueError):
            raise TrihydroError("%s: not a valid OFF file (no vertex count after 'OFF')"
                                % path)
        vals = body[3:3 + 3 * nv]
        if len(vals) < 3 * nv:
            raise TrihydroError("%s: truncated OFF file (%d vertices announced, %d numbers "
                                "found)" % (path, nv, len(vals)))
        rows = [vals[i:i + 3] for i in range(0, 3 * nv, 3)] if nv else []
        _check_off_faces(path, data, nv, body[1] if len(body) > 1 else b"")
    if not rows:
        return
    try:
        raw = np.array(rows, dtype=np.bytes_).astype(np.float64)
    except ValueError:
        raise TrihydroError("%s: %r is not a number (in a vertex line)"
                            % (path, _first_bad_number(rows).decode("latin-1")))
    _check_finite(path, raw, "vertex", 1)


def _check_off_faces(path, data, nv, nf_text):
    """The faces an OFF's header announces against its face lines (one a face, after
    the ``nv`` vertex lines): trimesh reads what is there, so 12 faces under a header of
    13 passed silently. Checked only where the layout is a vertex to a line."""
    try:
        nf = int(nf_text)
    except ValueError:
        raise TrihydroError("%s: not a valid OFF file (no face count after the vertex "
                            "count)" % path)
    lines = [ln.split() for ln in re.sub(rb"#[^\n]*", b"", data).split(b"\n")]
    lines = [ln for ln in lines if ln]
    start = 1 if len(lines[0]) > 1 else 2         # the counts on the OFF line, or after it
    verts = lines[start:start + nv]
    if len(verts) < nv or any(len(ln) < 3 for ln in verts):
        return                                    # not a vertex to a line: trimesh decides
    held = len(lines) - start - nv
    if held != nf:
        raise TrihydroError("%s: the OFF header announces %d faces, but %d face lines "
                            "follow the %d vertices (truncated, or a wrong count)"
                            % (path, nf, held, nv))
