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
import os
import re
import stat
from pathlib import Path as FsPath

import yaml

from toolkit.errors import FileFormatError

__all__ = [
    "Loader",
    "loads",
    "load_file",
    "read_text",
    "read_bytes",
    "HAS_LIBYAML",
    "MAX_FILE_BYTES",
    "MAX_ALIAS_NODES",
]

HAS_LIBYAML = bool(getattr(yaml, "__with_libyaml__", False))
_Base = yaml.CSafeLoader if HAS_LIBYAML else yaml.SafeLoader


#: Largest file :func:`read_text` reads [bytes]: a 10 MB path file is the largest the toolkit is measured on.
MAX_FILE_BYTES = 64 * 2**20
#: Most nodes that aliases may add to a document: a YAML "billion laughs" (a nest of ``&a [*b, *b, ...]``)
#: is a few hundred bytes that expand to 10^9 nodes; a document without aliases never comes near.
MAX_ALIAS_NODES = 1_000_000


class Loader(_Base):  # type: ignore[misc, valid-type]
    """Safe loader (C parser when available) that also reads YAML 1.2 floats such as ``5e-1``.

    Stricter than ``yaml.safe_load`` where YAML's leniency hides a typo or an attack: a key given twice in
    one mapping is an error (not the last value silently), an alias that refers to its own enclosing node
    is an error (no recursive structures), and aliases may add at most :data:`MAX_ALIAS_NODES` nodes.
    """

    def get_single_data(self):
        node = self.get_single_node()
        if node is None:
            return None
        _check_node_graph(node)
        return self.construct_document(node)

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue  # merged keys may be overridden: that is what << is for
                key = self.construct_object(key_node, deep=True)
                try:
                    dup = key in seen
                    seen.add(key)
                except TypeError:  # an unhashable key: the constructor reports it
                    continue
                if dup:
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark, _duplicate(key), key_node.start_mark
                    )
        return super().construct_mapping(node, deep=deep)


def _duplicate(key) -> str:
    from toolkit.errors import fmt

    return f"the key {fmt(key)} is given twice (YAML would silently keep the last value)"


def _check_node_graph(root):
    """Refuse a recursive alias and an alias expansion beyond :data:`MAX_ALIAS_NODES` (PyYAML's node graph)."""
    size: dict = {}
    open_: set = set()
    stack = [(root, False)]
    expanded = 0
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            open_.discard(key)
            kids = node.value if isinstance(node, yaml.SequenceNode) else [c for kv in node.value for c in kv]
            size[key] = 1 + sum(size[id(c)] for c in kids)
            continue
        if key in size:
            expanded += size[key]  # a node met again is an alias: it adds its whole expansion
            if expanded > MAX_ALIAS_NODES:
                raise yaml.YAMLError(_bomb())
            continue
        if key in open_:
            mark = node.start_mark
            raise yaml.MarkedYAMLError(problem="an alias refers to its own enclosing node", problem_mark=mark)
        if isinstance(node, yaml.ScalarNode):
            size[key] = 1
            continue
        open_.add(key)
        stack.append((node, True))
        kids = node.value if isinstance(node, yaml.SequenceNode) else [c for kv in node.value for c in kv]
        stack.extend((c, False) for c in reversed(kids))


def _bomb() -> str:
    return f"aliases expand to more than {MAX_ALIAS_NODES:,} nodes (a YAML alias bomb?)"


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
    stack: list = []  # frames [container, pending key, nodes so far, anchor]; key _NONE while a mapping waits
    sizes: dict = {}  # anchor -> nodes of its expansion (a scalar 1); absent while its container is open
    expanded = 0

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

    def emit(obj, n=1):
        nonlocal root
        if not stack:
            root = obj
            return
        frame = stack[-1]
        frame[2] += n
        box = frame[0]
        if type(box) is list:
            box.append(obj)
        elif frame[1] is _NONE:
            if type(obj) in (dict, list):
                raise _Fallback  # a complex key: let PyYAML report or build it
            if obj in box:
                raise _Fallback  # a duplicate key: PyYAML's constructor names it with its line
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
                    sizes[ev.anchor] = 1
                emit(obj)
            elif kind is MStart or kind is SStart:
                if ev.tag is not None and ev.tag not in ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"):
                    raise _Fallback
                box = {} if kind is MStart else []
                if ev.anchor is not None:
                    anchors[ev.anchor] = box
                emit(box, 0)  # its nodes are counted when it ends
                stack.append([box, _NONE, 1, ev.anchor])
            elif kind is MEnd or kind is SEnd:
                frame = stack.pop()
                if frame[3] is not None:
                    sizes[frame[3]] = frame[2]
                if stack:
                    stack[-1][2] += frame[2]
            elif kind is Alias:
                if ev.anchor not in sizes:
                    raise _Fallback  # unknown or recursive (its node is still open): PyYAML words the error
                expanded += sizes[ev.anchor]
                if expanded > MAX_ALIAS_NODES:
                    raise FileFormatError(_bomb())
                emit(anchors[ev.anchor], sizes[ev.anchor])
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
    except FileFormatError as exc:
        raise FileFormatError(f"{source}: not valid YAML: {exc}") from None
    except ValueError as exc:  # int('1' * 5000): more digits than Python converts (sys.get_int_max_str_digits)
        raise FileFormatError(f"{source}: not valid YAML: a number too long to read ({str(exc)[:60]}...)") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or (str(exc) if type(exc) is yaml.YAMLError else None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        why = f": {problem}" if problem else ""
        raise FileFormatError(f"{source}: not valid YAML{where}{why}") from None
    except (IndexError, TypeError, KeyError, AttributeError, OverflowError) as exc:  # PyYAML's constructors on
        # values their tag cannot hold (`!!float ''` raises IndexError, `!!timestamp x` others): not YAML we read
        raise FileFormatError(
            f"{source}: not valid YAML (a tagged value that cannot be built: {type(exc).__name__})"
        ) from None
    except RecursionError:  # pathological nesting ([[[[...]]]]) exhausts the constructor's stack
        raise FileFormatError(f"{source}: not valid YAML (nested too deeply)") from None


_KINDS = (
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def read_bytes(file, what: str = "file", limit: int | None = None) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes (:data:`MAX_FILE_BYTES`), else one error line.

    A FIFO, a device (``/dev/zero``, ``/dev/stdin``) or a socket is refused from its ``stat`` before it is
    opened (a FIFO would block, ``/dev/zero`` never ends); the file is opened non-blocking, checked again on
    the open descriptor, and at most ``limit + 1`` bytes are read, so a file that grows is still cut.
    """
    p = FsPath(file)
    limit = MAX_FILE_BYTES if limit is None else limit
    try:
        st = os.stat(p)
        kind = next((name for test, name in _KINDS if test(st.st_mode)), None)
        if stat.S_ISDIR(st.st_mode):
            raise IsADirectoryError
        if kind is not None:
            raise FileFormatError(f"{p}: is {kind}, not a regular file (expected a {what})")
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
        with os.fdopen(fd, "rb") as fh:
            st = os.fstat(fh.fileno())
            if not stat.S_ISREG(st.st_mode):  # swapped between stat and open
                raise FileFormatError(f"{p}: is not a regular file (expected a {what})")
            if st.st_size > limit:
                raise FileFormatError(f"{p}: {_size(st.st_size)}, larger than the limit of {_size(limit)} for a {what}")
            parts, n = [], 0
            while n <= limit:  # st_size first (one read), then 1 MiB at a time: a file may grow (or be /proc)
                part = fh.read(min(limit + 1 - n, st.st_size + 1 if not parts else 2**20))
                if not part:
                    break
                parts.append(part)
                n += len(part)
            raw = b"".join(parts)
    except FileFormatError:
        raise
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
        if exc.errno == errno.ELOOP:
            raise FileFormatError(f"{str(p)[:200]}: a loop of symbolic links (expected a {what})") from None
        raise FileFormatError(f"{str(p)[:200]}: cannot read the {what} ({exc.strerror})") from None
    except ValueError:  # a NUL in the name
        raise FileFormatError(f"{str(p)[:200]!r}: a file name cannot hold a NUL character") from None
    if len(raw) > limit:
        raise FileFormatError(f"{p}: larger than the limit of {_size(limit)} for a {what}")
    return raw


def _size(n: int) -> str:
    return f"{n / 2**20:.3g} MiB" if n >= 2**20 else f"{n} bytes"


def read_text(file, what: str = "file") -> str:
    """Read a UTF-8 text file; every failure is one :class:`FileFormatError` line naming the file.

    Parameters
    ----------
    file : str or os.PathLike
        The file (a regular file of at most :data:`MAX_FILE_BYTES`; see :func:`read_bytes`).
    what : str
        What the file should be ("path file", "scenario file"), for the messages.
    """
    p = FsPath(file)
    raw = read_bytes(p, what)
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


def exists(p) -> bool:
    """Whether a name exists (a dangling symbolic link too); a name the OS refuses counts, for the reader to report."""
    try:
        return p.exists() or p.is_symlink()
    except OSError:  # a name the OS refuses (too long): let the reader report it
        return True


def load_file(file, what: str = "YAML file"):
    """Read and parse a YAML file (see :func:`read_text` and :func:`loads`)."""
    return loads(read_text(file, what), source=str(file))
