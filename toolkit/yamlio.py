"""One YAML loader for every file the toolkit reads (paths, scenarios, campaigns).

Three things the plain ``yaml.safe_load`` gets wrong for a user:

- **Floats as a person writes them.** PyYAML implements YAML 1.1, whose float
  pattern needs a dot, so ``5e-1`` and ``1e-3`` load as *strings* and are then
  rejected as "must be a number". YAML 1.2 (and every programming language)
  reads them as floats; so does this loader. ``.inf``, ``.nan`` stay floats
  (the validators reject them by name).
- **Speed.** libyaml's C parser (``yaml.CSafeLoader``) is used when PyYAML was
  built with it: about 3x faster on a 10 MB file than the pure-Python parser.
- **Errors.** A missing file, a directory, a file that is not UTF-8 text, a
  file that is not YAML: each is one :class:`~toolkit.errors.FileFormatError`
  line that names the file (and the line and column for a syntax error).
  Field errors elsewhere are written ``file: field.path: message``.
"""

from __future__ import annotations

import errno
import re
from pathlib import Path as FsPath

import yaml

from toolkit.errors import FileFormatError

__all__ = ["Loader", "loads", "load_file", "read_text", "HAS_LIBYAML"]

HAS_LIBYAML = bool(getattr(yaml, "__with_libyaml__", False))
_Base = yaml.CSafeLoader if HAS_LIBYAML else yaml.SafeLoader


class Loader(_Base):  # type: ignore[misc, valid-type]
    """Safe loader (C parser when available) that also reads YAML 1.2 floats such as ``5e-1``."""


# YAML 1.1's float needs a '.'; YAML 1.2's core schema does not: 1e3, 5e-1, -2E+4, 1.e-3.
_FLOAT_12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")
Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789"))


class _Fallback(Exception):
    """The document uses a feature the fast constructor leaves to PyYAML (tags, merge keys, complex keys)."""


_INT_10 = re.compile(r"[-+]?(?:0|[1-9][0-9]*)")
_FLOAT_SIMPLE = re.compile(r"[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|[-+]?[0-9]+[eE][-+]?[0-9]+")


def _fast(text: str):
    """Build the document from libyaml's events, without PyYAML's node graph.

    PyYAML composes a Python node object per value and then constructs from the
    nodes; on a 10 MB path file that costs about 9/10 of the load time. Here the
    events are consumed directly. Plain scalars are resolved with two regular
    expressions for the common decimal forms and with the loader's own resolver
    (memoised) otherwise, so the values are exactly those :class:`Loader` gives.
    """
    loader = Loader(text)
    resolve, construct = loader.resolve, loader.construct_object
    memo: dict = {}
    anchors: dict = {}
    int_match, float_match = _INT_10.fullmatch, _FLOAT_SIMPLE.fullmatch
    root = _NONE = object()
    stack: list = []  # frames [container, pending key]; key _NONE while a mapping waits for a key

    def plain(value):
        if int_match(value):
            return int(value)
        if float_match(value):
            return float(value)
        hit = memo.get(value, _NONE)
        if hit is _NONE:
            node = yaml.ScalarNode(resolve(yaml.ScalarNode, value, (True, False)), value)
            if node.tag == "tag:yaml.org,2002:merge":
                raise _Fallback
            hit = construct(node, deep=True)
            memo[value] = hit
        return hit

    def emit(obj):
        nonlocal root
        if not stack:
            root = obj
            return
        frame = stack[-1]
        box = frame[0]
        if type(box) is list:
            box.append(obj)
        elif frame[1] is _NONE:
            if type(obj) in (dict, list):
                raise _Fallback  # a complex key: let PyYAML report or build it
            frame[1] = obj
        else:
            box[frame[1]] = obj
            frame[1] = _NONE

    Scalar, MStart, MEnd, SStart, SEnd = (
        yaml.ScalarEvent,
        yaml.MappingStartEvent,
        yaml.MappingEndEvent,
        yaml.SequenceStartEvent,
        yaml.SequenceEndEvent,
    )
    Alias, DocStart = yaml.AliasEvent, yaml.DocumentStartEvent
    docs = 0
    try:
        while loader.check_event():
            ev = loader.get_event()
            kind = type(ev)
            if kind is Scalar:
                if ev.tag is not None and ev.tag != "!":
                    raise _Fallback
                obj = plain(ev.value) if ev.implicit[0] else ev.value
                if ev.anchor is not None:
                    anchors[ev.anchor] = obj
                emit(obj)
            elif kind is MStart or kind is SStart:
                if ev.tag is not None and ev.tag not in ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"):
                    raise _Fallback
                box = {} if kind is MStart else []
                if ev.anchor is not None:
                    anchors[ev.anchor] = box
                emit(box)
                stack.append([box, _NONE])
            elif kind is MEnd or kind is SEnd:
                stack.pop()
            elif kind is Alias:
                if ev.anchor not in anchors:
                    raise _Fallback  # PyYAML words the error
                emit(anchors[ev.anchor])
            elif kind is DocStart:
                docs += 1
                if docs > 1:
                    raise _Fallback  # PyYAML reports "expected a single document"
    finally:
        loader.dispose()
    return None if root is _NONE else root


def loads(text: str, source: str = "<string>"):
    """Parse YAML text; a syntax error is one line naming ``source``, the line and the column."""
    try:
        try:
            return _fast(text)
        except _Fallback:
            return yaml.load(text, Loader=Loader)  # noqa: S506 - Loader is a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        why = f": {problem}" if problem else ""
        raise FileFormatError(f"{source}: not valid YAML{where}{why}") from None
    except RecursionError:  # pathological nesting ([[[[...]]]]) exhausts the constructor's stack
        raise FileFormatError(f"{source}: not valid YAML (nested too deeply)") from None


def read_text(file, what: str = "file") -> str:
    """Read a UTF-8 text file; every failure is one :class:`FileFormatError` line naming the file.

    Parameters
    ----------
    file : str or os.PathLike
        The file.
    what : str
        What the file should be ("path file", "scenario file"), for the messages.
    """
    p = FsPath(file)
    try:
        raw = p.read_bytes()
    except IsADirectoryError:
        raise FileFormatError(f"{p}: is a directory, expected a {what}") from None
    except FileNotFoundError:
        raise FileFormatError(f"{p}: no such file (expected a {what})") from None
    except NotADirectoryError:
        raise FileFormatError(f"{p}: no such file (a parent is not a directory)") from None
    except PermissionError:
        raise FileFormatError(f"{p}: cannot read the {what} (permission denied)") from None
    except OSError as exc:
        if exc.errno == errno.ENAMETOOLONG:
            raise FileFormatError(f"{str(p)[:60]}...: file name too long ({len(str(p))} characters)") from None
        raise FileFormatError(f"{p}: cannot read the {what} ({exc.strerror})") from None
    if b"\x00" in raw[:8192]:
        raise FileFormatError(f"{p}: is a binary file, expected a {what} (YAML text)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise FileFormatError(
            f"{p}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at line {line}), expected a {what}"
        ) from None
    return text.removeprefix("\ufeff")  # a UTF-8 byte-order mark is not part of the content


def load_file(file, what: str = "YAML file"):
    """Read and parse a YAML file (see :func:`read_text` and :func:`loads`)."""
    return loads(read_text(file, what), source=str(file))
