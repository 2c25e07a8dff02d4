"""Point-set files of the two reference toolkits, csv, and .npy.

- UTK (Unicorn Toolkit): one point per line, coordinates separated by spaces, 17
  significant digits; a line ``#`` separates realisations.
- PSA (Point Set Analysis, Schlomer and Heck): the number of points on the first line,
  then one ``x y`` pair per line.
- ``.npy``: an array (n, d) or (realisations, n, d).
"""

from __future__ import annotations

import os

import numpy as np


def to_utk(patterns) -> str:
    """UTK text for one pattern (n, d) or several (k, n, d)."""
    patterns = np.asarray(patterns, dtype=np.float64)
    if patterns.ndim == 2:
        patterns = patterns[None]
    blocks = ["\n".join(" ".join(f"{v:.17g}" for v in row) for row in p) for p in patterns]
    return "\n#\n".join(blocks) + "\n"


def to_psa(points) -> str:
    """PSA text for one 2D pattern (n, 2)."""
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"the PSA format holds one 2D pattern (n, 2), got shape {points.shape}")
    return f"{len(points)}\n" + "".join(f"{x:.17g} {y:.17g}\n" for x, y in points)


NPY_MAGIC = b"\x93NUMPY"


def read_points(path):
    """Realisations ``(k, n, d)`` float64 in [0, 1) from a point file, or ValueError.

    One reader for every command that takes point files (``analyse``, ``audit``). The
    format comes from the content, the suffix only where the content allows two:

    - ``.npy`` (by its magic bytes): an array ``(n, d)`` or ``(k, n, d)``, loaded with
      ``allow_pickle=False`` (a file of Python objects is refused, never unpickled);
    - csv: comma-separated rows, an optional header line of names;
    - PSA: the number of points alone on the first line, then one row a point;
    - UTK: whitespace-separated rows, a line starting with ``#`` between realisations.

    Every message names the file; points outside [0, 1) (1.0 included) are refused with
    their count and the first of them, as are non-finite values and ragged rows.
    """
    path = os.fspath(path)
    if os.path.isdir(path):
        raise ValueError(f"{path!r} is a folder; give a point file")
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except FileNotFoundError:
        raise ValueError(f"no such point file: {path!r}") from None
    except OSError as exc:
        raise ValueError(f"{path!r}: {exc.strerror}") from None
    if data.startswith(NPY_MAGIC):
        points, where = _npy_points(path), _array_row
    elif path.lower().endswith((".npy", ".npz")):
        raise ValueError(f"{path!r} is not a .npy array file (no .npy header)")
    else:
        points, where = _text_points(path, data)
    return _in_unit_cube(path, points, where)


def _npy_points(path):
    try:
        array = np.load(path, allow_pickle=False)
    except ValueError as exc:
        if "allow_pickle" in str(exc):
            raise ValueError(f"{path!r} is not a point array: it holds Python objects, which "
                             "samplab never unpickles; save a float array") from None
        raise ValueError(f"{path!r} is not a readable .npy file ({exc})") from None
    if array.dtype.kind not in "fiu" or array.ndim not in (2, 3) or 0 in array.shape:
        raise ValueError(f"{path!r}: a point array is (n, d) or (k, n, d) numbers with n, d >= 1, "
                         f"got shape {array.shape} of {array.dtype}")
    array = np.asarray(array, dtype=np.float64)
    return array[None] if array.ndim == 2 else array


def _array_row(index):
    k, i = index
    return f"realisation {k}, point {i}"


def _text_points(path, data):
    """(points (k, n, d), where) of a csv, UTK or PSA text file's bytes."""
    lines = _text_lines(path, data)
    comma = any("," in line for _, line in lines)
    blocks, numbers = _realisations(path, _without_header(path, lines, comma), comma)
    points = np.array(blocks, dtype=np.float64)
    line_of = np.array(numbers).reshape(points.shape[:2])
    return points, lambda index: f"line {line_of[index]}"


def _text_lines(path, data):
    """The file's non-blank lines as (line number, stripped text), or ValueError for
    binary content or an empty file."""
    if b"\0" in data:
        offset = data.index(b"\0")
        raise ValueError(f"{path!r} is not a point file: binary content (a NUL byte at "
                         f"offset {offset})")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path!r} is not a point file: binary content (byte "
                         f"0x{data[exc.start]:02x} at offset {exc.start} is not UTF-8 text)") from None
    lines = [(number, line.strip()) for number, line in enumerate(text.splitlines(), 1)
             if line.strip()]
    if not lines:
        raise ValueError(f"{path!r}: empty point file")
    return lines


def _without_header(path, lines, comma):
    """``lines`` without a csv header of column names or a PSA count line (checked)."""
    first = lines[0][1]
    if not first.startswith("#") and not _numeric(first.split(",") if comma else first.split()):
        if len(lines) == 1:
            raise ValueError(f"{path!r}: a csv header and no points")
        return lines[1:]
    if not comma and len(first.split()) == 1 and first.isdigit() and len(lines) > 1 \
            and len(lines[1][1].split()) > 1:   # PSA: the count alone, then rows
        if len(lines) - 1 != int(first):
            raise ValueError(f"{path!r}: the PSA header says {int(first)} points, the file "
                             f"holds {len(lines) - 1}")
        return lines[1:]
    return lines


def _realisations(path, lines, comma):
    """(blocks of rows, the line number of each row): UTK separates realisations by
    '#' lines; every row as wide as the first, every block as long as the others."""
    blocks, block, numbers, width = [], [], [], None
    for number, line in lines:
        if line.startswith("#"):                # UTK: between realisations
            if block:
                blocks.append(block)
            block = []
            continue
        row = _row(path, number, line, comma)
        width = len(row) if width is None else width
        if len(row) != width:
            raise ValueError(f"{path!r} line {number}: {len(row)} values, the first row has {width}")
        block.append(row)
        numbers.append(number)
    if block:
        blocks.append(block)
    if not blocks:
        raise ValueError(f"{path!r}: no points")
    if len({len(b) for b in blocks}) != 1:
        raise ValueError(f"{path!r}: realisations of different sizes {sorted({len(b) for b in blocks})}")
    return blocks, numbers


def _row(path, number, line, comma):
    try:
        return [float(v) for v in (line.split(",") if comma else line.split())]
    except ValueError:
        raise ValueError(f"{path!r} line {number}: {line[:60]!r} is not a row of numbers "
                         "(csv, UTK or PSA)") from None


def _numeric(fields):
    try:
        [float(v) for v in fields]
    except ValueError:
        return False
    return True


def _in_unit_cube(path, points, where):
    bad = ~np.isfinite(points).all(axis=-1) | ((points < 0) | (points >= 1)).any(axis=-1)
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        values = ", ".join(map(repr, points[first].tolist()))
        count = int(bad.sum())
        raise ValueError(f"{path!r}: {count} point{'s' if count > 1 else ''} outside [0, 1) (or "
                         f"not finite), the first at {where(first)}: {values}")
    return points
