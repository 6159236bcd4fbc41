# SPDX-License-Identifier: Apache-2.0
"""rosbag2 (MCAP storage) reading and writing for the bag tools, on ``rosbags`` (no rclpy).

* :func:`typestore`: the ROS 2 Jazzy types plus ``tipover_msgs`` (parsed from the installed
  ``share/tipover_msgs/msg/*.msg`` or the source tree's ``msg_defs/msg``), so the full message
  definitions (with dependencies) are embedded in every bag written: Foxglove, ``ros2 bag`` and
  ``mcap-ros2-support`` decode them without this package.
* :class:`BagWriter`: rosbags ``Writer`` version 9, ``StoragePlugin.MCAP``, zstd chunks, the
  offered QoS per topic; writes into a hidden temporary folder next to the target and renames it
  into place only on :meth:`BagWriter.close` (a failed or killed run leaves no bag that looks
  complete).
* :class:`BagReader`: opens and checks a bag (metadata.yaml present and well-formed, storage
  files present, message types known), iterates messages in time order and checks at the end
  that the files held as many messages as metadata.yaml says (a truncated file otherwise passes
  silently). Every problem raises a :mod:`tipover_monitor.bag.errors` error naming the file.
* :func:`new_message` / :func:`serialize`: default-initialized rosbags messages that the
  ``conversions.fill_*`` functions fill like rclpy messages.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
import contextlib
from dataclasses import dataclass
import functools
import os
from pathlib import Path
import shutil
from typing import Any

import numpy as np

from tipover_monitor.bag.errors import (
    BagDataError,
    BagOpenError,
    BagOutputError,
    BagTopicError,
)

MSG_PACKAGE = 'tipover_msgs'
_STORE: Any = None

_NP = {'float64': np.float64, 'float32': np.float32, 'int8': np.int8, 'uint8': np.uint8,
       'int16': np.int16, 'uint16': np.uint16, 'int32': np.int32, 'uint32': np.uint32,
       'int64': np.int64, 'uint64': np.uint64, 'bool': np.bool_, 'byte': np.uint8,
       'octet': np.uint8, 'char': np.uint8}


def msg_dirs() -> list[Path]:
    """Where the tipover_msgs .msg files are looked for (first hit wins)."""
    out = []
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            out.append(Path(prefix) / 'share' / MSG_PACKAGE / 'msg')
    import sys
    out.append(Path(sys.prefix) / 'share' / MSG_PACKAGE / 'msg')
    out.append(Path(__file__).resolve().parents[2] / 'msg_defs' / 'msg')
    return out


def typestore() -> Any:
    """ROS 2 Jazzy typestore with tipover_msgs registered (cached)."""
    global _STORE
    if _STORE is None:
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore

        store = get_typestore(Stores.ROS2_JAZZY)
        for d in msg_dirs():
            files = sorted(d.glob('*.msg')) if d.is_dir() else []
            if files:
                add: dict[str, Any] = {}
                for f in files:
                    add.update(get_types_from_msg(f.read_text(), f'{MSG_PACKAGE}/msg/{f.stem}'))
                store.register(add)
                break
        else:
            raise BagTopicError(f'{MSG_PACKAGE} message definitions not found in '
                                f'{", ".join(map(str, msg_dirs()))}')
        _STORE = store
    return _STORE


def ros_type_name(msgtype: str) -> str:
    """'pkg/msg/Name' (bag) -> the same; also accepts 'pkg/Name'."""
    parts = msgtype.split('/')
    return f'{parts[0]}/msg/{parts[-1]}' if len(parts) == 2 else msgtype


# --- messages -----------------------------------------------------------------------------

def _default(store: Any, node: tuple[Any, Any]) -> Any:
    from rosbags.interfaces import Nodetype

    kind, detail = node
    if kind == Nodetype.BASE:
        name = detail[0]
        return '' if name == 'string' else (False if name == 'bool' else
                                            (0.0 if name.startswith('float') else 0))
    if kind == Nodetype.NAME:
        return new_message(store, detail)
    sub, length = detail
    if sub[0] == Nodetype.BASE and sub[1][0] != 'string':
        return np.zeros(length if kind == Nodetype.ARRAY else 0, dtype=_NP[sub[1][0]])
    return [_default(store, sub) for _ in range(length if kind == Nodetype.ARRAY else 0)]


def new_message(store: Any, msgtype: str) -> Any:
    """A default-initialized (zeros, '', empty) rosbags message of ``msgtype``."""
    _, fields = store.fielddefs[msgtype]
    return store.types[msgtype](**{name: _default(store, node) for name, node in fields})


def _normalize(store: Any, msg: Any, msgtype: str) -> None:
    """Lists assigned to primitive sequence fields -> numpy arrays (what rosbags serializes)."""
    from rosbags.interfaces import Nodetype

    for name, (kind, detail) in store.fielddefs[msgtype][1]:
        val = getattr(msg, name)
        if kind == Nodetype.NAME:
            _normalize(store, val, detail)
        elif kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
            sub = detail[0]
            if sub[0] == Nodetype.BASE and sub[1][0] != 'string':
                if not isinstance(val, np.ndarray):
                    setattr(msg, name, np.asarray(val, dtype=_NP[sub[1][0]]))
            elif sub[0] == Nodetype.NAME:
                for v in val:
                    _normalize(store, v, sub[1])


def from_object(store: Any, obj: Any, msgtype: str) -> Any:
    """A rosbags message of ``msgtype`` from any object with the same fields (an rclpy msg)."""
    from rosbags.interfaces import Nodetype

    def conv(node: tuple[Any, Any], val: Any) -> Any:
        kind, detail = node
        if kind == Nodetype.BASE:
            return val
        if kind == Nodetype.NAME:
            return from_object(store, val, detail)
        sub = detail[0]
        if sub[0] == Nodetype.BASE and sub[1][0] != 'string':
            dt = _NP[sub[1][0]]
            if isinstance(val, (bytes, bytearray)):
                return np.frombuffer(bytes(val), dtype=np.uint8).astype(dt)
            return np.asarray(list(val) if not isinstance(val, np.ndarray) else val, dtype=dt)
        return [conv(sub, v) for v in val]

    _, fields = store.fielddefs[msgtype]
    return store.types[msgtype](**{n: conv(node, getattr(obj, n)) for n, node in fields})


def has_wide_sequences(store: Any, msgtype: str, _seen: set[str] | None = None) -> bool:
    """True if ``msgtype`` holds (nested) sequences of 8-byte primitives: Fast-CDR (rclpy)
    pads those even when empty, and rosbags then refuses the bytes (size mismatch)."""
    from rosbags.interfaces import Nodetype

    seen = _seen if _seen is not None else set()
    if msgtype in seen:
        return False
    seen.add(msgtype)
    for _, (kind, detail) in store.fielddefs[msgtype][1]:
        if kind == Nodetype.NAME and has_wide_sequences(store, detail, seen):
            return True
        if kind == Nodetype.SEQUENCE:
            sub = detail[0]
            if sub[0] == Nodetype.BASE and sub[1][0] in ('float64', 'int64', 'uint64'):
                return True
            if sub[0] == Nodetype.NAME and has_wide_sequences(store, sub[1], seen):
                return True
    return False


def canonical_cdr(store: Any, raw: bytes, msgtype: str, cls: Any) -> tuple[bytes, bool]:
    """rclpy/Fast-CDR bytes as every reader takes them; True if they had to be re-encoded.

    Fast-CDR aligns after the length of an *empty* sequence of 8-byte primitives; rosbags then
    refuses the message (size mismatch). Such messages are decoded with rclpy (``cls``) and
    re-encoded without that padding; rclpy and mcap-ros2-support read both forms, the values
    are unchanged. Only called for types where :func:`has_wide_sequences` is True."""
    try:
        store.deserialize_cdr(raw, msgtype)
        return raw, False
    except Exception:
        from rclpy.serialization import deserialize_message

        msg = deserialize_message(raw, cls)
        return serialize(store, from_object(store, msg, msgtype), msgtype), True


def serialize(store: Any, msg: Any, msgtype: str) -> bytes:
    _normalize(store, msg, msgtype)
    return bytes(store.serialize_cdr(msg, msgtype))


# --- QoS ----------------------------------------------------------------------------------

def qos(reliable: bool = True, transient_local: bool = False, depth: int = 10) -> Any:
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,
    )

    inf = QosTime(0x7FFFFFFF, 0xFFFFFFFF)   # rmw's "infinite" as rosbag2 writes it
    return Qos(QosHistory.KEEP_LAST, depth,
               QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE,
               inf, inf, QosLiveliness.AUTOMATIC, inf, False)


# --- writer -------------------------------------------------------------------------------

class BagWriter:
    """Write a rosbag2 MCAP bag at ``path`` via a hidden temporary folder; see module doc."""

    def __init__(self, path: str | Path, *, overwrite: bool = False, compress: bool = True) -> None:
        from rosbags.rosbag2 import StoragePlugin, Writer

        self.path = Path(path)
        if self.path.exists() and not overwrite:
            raise BagOutputError(f'{self.path}: already exists (use --overwrite)')
        self.overwrite = overwrite
        self._tmp_parent = self.path.parent / f'.{self.path.name}.partial-{os.getpid()}'
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            shutil.rmtree(self._tmp_parent, ignore_errors=True)
            self._tmp_parent.mkdir()
        except OSError as exc:
            raise BagOutputError(f'{self.path}: cannot create: {exc}') from exc
        self.store = typestore()
        self._w = Writer(self._tmp_parent / self.path.name, version=9,
                         storage_plugin=StoragePlugin.MCAP)
        if compress:
            from rosbags.rosbag2 import CompressionFormat, CompressionMode
            self._w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self._w.open()
        self.conns: dict[str, Any] = {}
        self.types: dict[str, str] = {}
        self.counts: dict[str, int] = {}
        self.closed = False

    def add_topic(self, topic: str, msgtype: str, offered_qos: Sequence[Any] = (), *,
                  msgdef: str | None = None, rihs01: str | None = None) -> None:
        """Register ``topic``; the definition comes from the typestore unless given."""
        msgtype = ros_type_name(msgtype)
        if topic in self.conns:
            if self.types[topic] != msgtype:
                raise BagTopicError(f'{self.path}: topic {topic} added as {self.types[topic]} '
                                    f'and as {msgtype}')
            return
        if msgdef is None and msgtype not in self.store.fielddefs:
            raise BagTopicError(f'{self.path}: topic {topic}: unknown message type {msgtype} '
                                '(no definition to embed)')
        self.conns[topic] = self._w.add_connection(
            topic, msgtype, typestore=self.store if msgdef is None else None, msgdef=msgdef,
            rihs01=rihs01, offered_qos_profiles=list(offered_qos))
        self.types[topic] = msgtype
        self.counts[topic] = 0

    def write(self, topic: str, t_ns: int, data: bytes | memoryview) -> None:
        self._w.write(self.conns[topic], int(t_ns), data)
        self.counts[topic] += 1

    def write_msg(self, topic: str, t_ns: int, msg: Any) -> None:
        self.write(topic, t_ns, serialize(self.store, msg, self.types[topic]))

    def close(self) -> Path:
        """Finish the bag (metadata.yaml) and move it into place; returns its path."""
        if self.closed:
            return self.path
        self.closed = True
        try:
            self._w.close()
            if self.path.exists():
                if not self.overwrite:
                    raise BagOutputError(f'{self.path}: appeared while writing')
                shutil.rmtree(self.path) if self.path.is_dir() else self.path.unlink()
            (self._tmp_parent / self.path.name).rename(self.path)
        except OSError as exc:
            self.abort()
            raise BagOutputError(f'{self.path}: cannot finish: {exc}') from exc
        finally:
            shutil.rmtree(self._tmp_parent, ignore_errors=True)
        return self.path

    def abort(self) -> None:
        """Drop everything written (nothing is left at ``path``)."""
        self.closed = True
        with contextlib.suppress(Exception):
            self._w.close()
        shutil.rmtree(self._tmp_parent, ignore_errors=True)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type: Any, *_: Any) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


# --- reader -------------------------------------------------------------------------------

@dataclass
class TopicInfo:
    name: str
    msgtype: str
    count: int
    qos: list[Any]
    connection: Any


class BagReader:
    """Open and check a rosbag2 bag (folder with metadata.yaml); see module doc."""

    def __init__(self, path: str | Path) -> None:
        from rosbags.highlevel import AnyReader, AnyReaderError
        from rosbags.rosbag2 import ReaderError

        self.path = Path(path)
        if not self.path.exists():
            raise BagOpenError(f'{self.path}: no such bag')
        if not self.path.is_dir():
            raise BagOpenError(f'{self.path}: not a rosbag2 folder (expected a directory with '
                               'metadata.yaml and the .mcap file)')
        meta = self.path / 'metadata.yaml'
        if not meta.is_file():
            raise BagOpenError(f'{meta}: missing (not a rosbag2 bag, or not finalized: a '
                               'recording killed with SIGKILL leaves no metadata)')
        self._check_metadata(meta)
        try:
            self.reader = AnyReader([self.path], default_typestore=typestore())
            self.reader.open()
        except (AnyReaderError, ReaderError, OSError, ValueError, KeyError, TypeError,
                AssertionError, EOFError) as exc:
            raise BagOpenError(f'{self.path}: cannot open: {_why(exc)}') from exc
        self.topics: dict[str, TopicInfo] = {}
        for c in self.reader.connections:
            t = self.topics.get(c.topic)
            if t is None:
                self.topics[c.topic] = TopicInfo(c.topic, c.msgtype, c.msgcount,
                                                 list(getattr(c.ext, 'offered_qos_profiles',
                                                              [])), c)
            else:
                t.count += c.msgcount
        self.start_ns = int(self.reader.start_time)
        self.end_ns = int(self.reader.end_time)

    def _check_metadata(self, meta: Path) -> None:
        import yaml

        try:
            doc = yaml.safe_load(meta.read_text())
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            raise BagOpenError(f'{meta}: malformed: {exc}') from exc
        info = doc.get('rosbag2_bagfile_information') if isinstance(doc, dict) else None
        if not isinstance(info, dict):
            raise BagOpenError(f'{meta}: malformed: no rosbag2_bagfile_information mapping')
        for key in ('version', 'storage_identifier', 'relative_file_paths',
                    'topics_with_message_count', 'message_count'):
            if key not in info:
                raise BagOpenError(f'{meta}: malformed: missing {key!r}')
        files = info['relative_file_paths']
        if not isinstance(files, list) or not files:
            raise BagOpenError(f'{meta}: malformed: relative_file_paths is empty')
        for f in files:
            if not (self.path / str(f)).is_file():
                raise BagOpenError(f'{self.path / str(f)}: storage file listed in metadata.yaml '
                                   'is missing')
        self.metadata = info

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.reader.close()

    def __enter__(self) -> BagReader:
        return self

    def __exit__(self, *_: Any) -> None:
        self.close()

    @property
    def duration(self) -> float:
        return max(0, self.end_ns - self.start_ns) * 1e-9

    def find(self, topic: str) -> TopicInfo | None:
        """A topic by name, with or without the leading '/'."""
        for name in (topic, '/' + topic.lstrip('/'), topic.lstrip('/')):
            if name in self.topics:
                return self.topics[name]
        return None

    def require(self, topic: str, msgtype: str) -> TopicInfo:
        t = self.find(topic)
        if t is None:
            raise BagTopicError(f'{self.path}: required topic {topic} ({msgtype}) missing; '
                                f'the bag has: {", ".join(sorted(self.topics)) or "no topics"}')
        if t.msgtype != msgtype:
            raise BagTopicError(f'{self.path}: topic {t.name} is {t.msgtype}, expected '
                                f'{msgtype}')
        self.check_decodable(t)
        return t

    def check_decodable(self, t: TopicInfo) -> None:
        if t.msgtype not in self.reader.typestore.fielddefs:
            raise BagTopicError(f'{self.path}: topic {t.name}: unknown message type '
                                f'{t.msgtype} (no definition in the bag or the typestore)')

    def messages(self, topics: Iterable[TopicInfo] | None = None, start_ns: int | None = None,
                 check_counts: bool = True) -> Iterator[tuple[TopicInfo, int, bytes]]:
        """(topic, log time ns, raw CDR) in log-time order; raises on a truncated file."""
        sel = list(self.topics.values()) if topics is None else list(topics)
        conns = [c for c in self.reader.connections if c.topic in {t.name for t in sel}]
        seen: dict[str, int] = {t.name: 0 for t in sel}
        try:
            for c, t_ns, raw in self.reader.messages(connections=conns, start=start_ns):
                seen[c.topic] += 1
                yield self.topics[c.topic], int(t_ns), raw
        except BagDataError:
            raise
        except Exception as exc:  # rosbags raises assorted errors on damaged chunks
            raise BagOpenError(f'{self.path}: damaged or truncated storage: {_why(exc)}') \
                from exc
        if check_counts and start_ns is None:
            for t in sel:
                if seen[t.name] != t.count:
                    raise BagDataError(f'{self.path}: topic {t.name}: metadata.yaml says '
                                       f'{t.count} messages, the storage holds '
                                       f'{seen[t.name]} (truncated or edited bag)')

    def decoder(self, t: TopicInfo) -> Callable[[bytes], Any]:
        """:meth:`decode` for topic ``t`` that stays usable after the reader is closed (it
        holds the type store the bag's definitions were loaded into)."""
        return functools.partial(_decode, self.reader.typestore, self.path, t.name, t.msgtype)

    def decode(self, t: TopicInfo, raw: bytes) -> Any:
        return _decode(self.reader.typestore, self.path, t.name, t.msgtype, raw)


def _decode(typestore: Any, path: Any, topic: str, msgtype: str, raw: bytes) -> Any:
    """One CDR message of a rosbag2 bag; a failure names the bag, topic and type."""
    try:
        return typestore.deserialize_cdr(raw, msgtype)
    except Exception as exc:
        raise BagDataError(f'{path}: topic {topic}: cannot decode a {msgtype} message: '
                           f'{_why(exc)}') from exc


def _why(exc: BaseException) -> str:
    s = str(exc) or type(exc).__name__
    return s if len(s) < 300 else s[:300] + '...'
