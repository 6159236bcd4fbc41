# SPDX-License-Identifier: Apache-2.0
"""Helpers of the bag tests: derive small (optionally damaged) bags from the sample bags."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from tipover_monitor.bag import bagio

REPO = Path(__file__).resolve().parents[2]
BAGS = REPO / 'bags'


def derive_bag(src: Path, dst: Path, seconds: float | None = None, *,
               drop: tuple[str, ...] = (), retype: dict[str, tuple[str, str]] | None = None,
               mutate: Callable[[str, int, Any], Any] | None = None) -> Path:
    """Copy ``src`` to ``dst`` (first ``seconds`` only); ``drop`` topics; ``retype`` a topic
    to (msgtype, msgdef) with empty payloads; ``mutate(topic, index, msg)`` may edit decoded
    messages (return the message, or None to keep the original bytes)."""
    retype = retype or {}
    with bagio.BagReader(src) as r:
        w = bagio.BagWriter(dst, overwrite=True)
        store = w.store
        idx: dict[str, int] = {}
        try:
            for t in r.topics.values():
                if t.name in drop:
                    continue
                if t.name in retype:
                    ty, d = retype[t.name]
                    rihs = None
                    if d is not None:
                        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
                        ts = get_typestore(Stores.EMPTY)
                        ts.register(get_types_from_msg(d, ty))
                        rihs = ts.hash_rihs01(ty)
                    w.add_topic(t.name, ty, t.qos, msgdef=d, rihs01=rihs)
                else:
                    w.add_topic(t.name, t.msgtype, t.qos, msgdef=t.connection.msgdef.data,
                                rihs01=t.connection.digest)
            end = None if seconds is None else r.start_ns + int(seconds * 1e9)
            for t, t_ns, raw in r.messages(check_counts=False):
                if end is not None and t_ns > end:
                    break
                if t.name in drop:
                    continue
                i = idx[t.name] = idx.get(t.name, -1) + 1
                if t.name in retype:
                    w.write(t.name, t_ns, b'\x00\x01\x00\x00' + b'\x00' * 8)
                    continue
                if mutate is not None:
                    m = mutate(t.name, i, r.decode(t, raw))
                    if m is not None:
                        raw = bagio.serialize(store, m, t.msgtype)
                w.write(t.name, t_ns, raw)
        except BaseException:
            w.abort()
            raise
        return w.close()
