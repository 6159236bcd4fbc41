# SPDX-License-Identifier: Apache-2.0
"""What our bags carry for Foxglove and rosbag2, checked with the independent ``mcap`` reader,
and the chunk check (mcap_check) against damaged copies."""

from __future__ import annotations

import json
from pathlib import Path
import shutil
import struct

from bagtools import (
    BAGS,
    OLD_AGGRESSIVE,
    chunk_offsets,
    derive_bag,
    flip_byte,
    mcap_file,
    mcap_messages,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
import pytest
import yaml

from tipover_monitor.bag import bagio, mcap_check, msgtypes
from tipover_monitor.bag.errors import BagDataError, BagOpenError


@pytest.fixture(scope='module')
def ours(tmp_path_factory):
    """2 s of a sample bag through our writer (zstd chunks)."""
    return derive_bag(BAGS / 'aggressive', tmp_path_factory.mktemp('w') / 'ours', 2.0)


@pytest.fixture(scope='module')
def tiny(tmp_path_factory):
    """A few small messages, uncompressed, several chunks (so every byte is reachable)."""
    path = tmp_path_factory.mktemp('t') / 'tiny'
    import tipover_monitor.bag.mcap_storage as S
    old, S.CHUNK_SIZE = S.CHUNK_SIZE, 300
    try:
        with bagio.BagWriter(path, compress=False) as w:
            w.add_topic('/valve_cmd', 'tipover_msgs/msg/ValveCommand', [bagio.qos()])
            w.add_topic('/risk', 'tipover_msgs/msg/TipOverRisk', [bagio.qos(True, True, 1)])
            for i in range(12):
                m = bagio.new_message(w.store, 'tipover_msgs/msg/ValveCommand')
                m.boom = 0.1 * i
                w.write_msg('/valve_cmd', 10**9 + i * 10**7, m)
                r = bagio.new_message(w.store, 'tipover_msgs/msg/TipOverRisk')
                r.level, r.reason = i % 4, f'reason {i}'
                w.write_msg('/risk', 10**9 + i * 10**7 + 1, r)
    finally:
        S.CHUNK_SIZE = old
    return path


def installed_hash(msgtype: str) -> str:
    """The RIHS01 hash rosidl computed for the installed type (its type description JSON),
    independent of rosbags' hash."""
    pkg, _, name = msgtype.split('/')
    for d in msgtypes.share_dirs():
        f = d / pkg / 'msg' / f'{name}.json'
        if f.is_file():
            hashes = json.loads(f.read_text())['type_hashes']
            return next(h['hash_string'] for h in hashes if h['type_name'] == msgtype)
    pytest.skip(f'no type description JSON installed for {msgtype}')


def test_channels_carry_the_type_hash_rosbag2_writes(ours):
    meta = yaml.safe_load((ours / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['ros_distro'] == 'jazzy'
    in_yaml = {t['topic_metadata']['name']: t['topic_metadata']['type_description_hash']
               for t in meta['topics_with_message_count']}
    with mcap_file(ours).open('rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    for ch in summary.channels.values():
        schema = summary.schemas[ch.schema_id]
        assert set(ch.metadata) == {'offered_qos_profiles', 'topic_type_hash'}, ch.topic
        assert ch.metadata['topic_type_hash'] == in_yaml[ch.topic]
        assert schema.encoding == 'ros2msg' and ch.message_encoding == 'cdr'
    # a topic this package writes from today's definition: the hash rosidl computed
    w_path = ours.with_name('fresh')
    with bagio.BagWriter(w_path, overwrite=True) as w:
        for ty in ('sensor_msgs/msg/Imu', 'tipover_msgs/msg/GroundTruth',
                   'tipover_msgs/msg/StabilityPrediction'):
            w.add_topic('/' + ty.rsplit('/', 1)[1].lower(), ty, [bagio.qos()])
    with mcap_file(w_path).open('rb') as f:
        summary = make_reader(f).get_summary()
    got = {summary.schemas[c.schema_id].name: c.metadata['topic_type_hash']
           for c in summary.channels.values()}
    assert got == {ty: installed_hash(ty) for ty in got}


def test_rosbag2_metadata_record(ours):
    with mcap_file(ours).open('rb') as f:
        recs = list(make_reader(f).iter_metadata())
    assert [r.name for r in recs] == ['rosbag2']
    assert recs[0].metadata['ROS_DISTRO'] == 'jazzy'
    embedded = yaml.safe_load(recs[0].metadata['serialized_metadata'])
    on_disk = yaml.safe_load((ours / 'metadata.yaml').read_text())
    assert embedded == on_disk['rosbag2_bagfile_information']


def test_schemas_keep_their_comments(tmp_path):
    """Foxglove shows the .msg comments: the embedded definition is the .msg text, and it
    still decodes (mcap-ros2-support parses it)."""
    path = tmp_path / 'defs'
    with bagio.BagWriter(path) as w:
        w.add_topic('/imu', 'sensor_msgs/msg/Imu', [bagio.qos()])
        w.add_topic('/truth', 'tipover_msgs/msg/GroundTruth', [bagio.qos()])
        imu = bagio.new_message(w.store, 'sensor_msgs/msg/Imu')
        imu.angular_velocity.y = 0.25
        w.write_msg('/imu', 5, imu)
        gt = bagio.new_message(w.store, 'tipover_msgs/msg/GroundTruth')
        gt.lift_rear = 0.012
        w.write_msg('/truth', 6, gt)
    msgs = mcap_messages(path)
    by_topic = {ch.topic: (sc, m) for sc, ch, m in msgs}
    imu_def = by_topic['/imu'][0].data.decode()
    assert imu_def.startswith((msgtypes.msg_file('sensor_msgs/msg/Imu') or Path()).read_text()
                              .rstrip('\n'))
    assert '# Accelerations should be in m/s^2' in imu_def
    assert f'{msgtypes.SEPARATOR}\nMSG: geometry_msgs/Quaternion\n' in imu_def
    gt_def = by_topic['/truth'][0].data.decode()
    assert '# Height of each edge above the undeformed spring line' in gt_def
    assert by_topic['/imu'][1].angular_velocity.y == 0.25
    assert by_topic['/truth'][1].lift_rear == 0.012


def test_every_crc_is_there_and_right(ours):
    """mcap's own stream reader checks the chunk CRCs and the data section CRC."""
    with mcap_file(ours).open('rb') as f:
        records = list(StreamReader(f, validate_crcs=True).records)
    footer = records[-1]
    assert type(footer).__name__ == 'Footer' and footer.summary_crc != 0
    with mcap_file(ours).open('rb') as f:
        chunks = [r for r in StreamReader(f, emit_chunks=True).records
                  if type(r).__name__ == 'Chunk']
    assert chunks and all(c.uncompressed_crc != 0 for c in chunks)
    s = mcap_check.scan(mcap_file(ours))
    assert s.chunks == len(chunks) == s.chunks_with_crc and s.data_crc_checked


def test_counts_match_both_readers(ours):
    with bagio.BagReader(ours) as r:
        r.verify()
        expected = {t.name: t.count for t in r.topics.values()}
    got: dict[str, int] = {}
    for _, ch, _ in mcap_messages(ours):
        got[ch.topic] = got.get(ch.topic, 0) + 1
    assert got == {k: n for k, n in expected.items() if n}     # no valve command in 2 s
    assert mcap_check.scan(mcap_file(ours)).topic_counts() == expected


def test_corrupted_chunk_names_chunk_and_offset(ours, tmp_path):
    bag = tmp_path / 'b'
    shutil.copytree(ours, bag)
    f = mcap_file(bag)
    offsets = chunk_offsets(f)
    k = len(offsets) // 2                              # a chunk mid-file
    flip_byte(f, offsets[k] + 200)                     # inside its compressed records
    with bagio.BagReader(bag) as r, pytest.raises(BagOpenError) as e:
        r.verify()
    assert f'chunk {k + 1} at byte {offsets[k]}' in str(e.value), e.value


def test_crc_mismatch_in_an_uncompressed_chunk(tiny, tmp_path):
    """zstd cannot notice a changed payload byte of an uncompressed chunk: only the CRC can."""
    bag = tmp_path / 'b'
    shutil.copytree(tiny, bag)
    f = mcap_file(bag)
    at = chunk_offsets(f)[1]
    flip_byte(f, at + 9 + 8 + 8 + 8 + 4 + 4 + 4 + 8 + 60)    # a byte of its records
    with pytest.raises(BagOpenError, match=f'chunk 2 at byte {at}: CRC mismatch'):
        mcap_check.scan(f)


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.data())
def test_any_damaged_byte_is_found(tiny, tmp_path, data):
    """Property: with every CRC written, a change of any one byte anywhere in the file is
    refused (BagOpenError) before any message is used."""
    src = mcap_file(tiny)
    size = src.stat().st_size
    offset = data.draw(st.integers(0, size - 1), label='offset')
    xor = data.draw(st.integers(1, 255), label='xor')
    f = tmp_path / f'{offset}.mcap'
    raw = bytearray(src.read_bytes())
    raw[offset] ^= xor
    f.write_bytes(bytes(raw))
    with pytest.raises(BagOpenError):
        mcap_check.scan(f)


@pytest.mark.parametrize('keep', [0.3, 0.6, 0.99])
def test_truncated_file(ours, tmp_path, keep):
    bag = tmp_path / 'b'
    shutil.copytree(ours, bag)
    f = mcap_file(bag)
    f.write_bytes(f.read_bytes()[:int(f.stat().st_size * keep)])
    with pytest.raises(BagOpenError, match=str(f)):
        mcap_check.scan(f)


def test_count_mismatch_is_data_error(ours, tmp_path):
    bag = tmp_path / 'b'
    shutil.copytree(ours, bag)
    meta = bag / 'metadata.yaml'
    doc = yaml.safe_load(meta.read_text())
    t = doc['rosbag2_bagfile_information']['topics_with_message_count'][0]
    t['message_count'] -= 1
    meta.write_text(yaml.safe_dump(doc))
    with bagio.BagReader(bag) as r, pytest.raises(BagDataError, match='metadata.yaml says'):
        r.verify()


def test_bags_without_crcs_are_still_checked():
    """A 0.1.0 bag (rosbags' writer: CRC 0) passes, and the check says what it could not do;
    the sample bags of this release (our writer) carry their CRCs, and all are checked."""
    with bagio.BagReader(OLD_AGGRESSIVE) as r:
        note = r.verify()
    assert 'without a CRC' in note and 'rosbags' in note
    for name in ('pick_and_place', 'aggressive', 'low_friction'):
        with bagio.BagReader(BAGS / name) as r:
            note = r.verify()
        assert 'without a CRC' not in note and 'CRC(s) checked' in note, note


def test_chunk_header_layout_matches_the_spec(ours):
    """Our chunk records parse with the field layout of the MCAP spec (cross-check of
    mcap_storage against mcap's reader: same sizes and CRCs)."""
    import zlib

    from backports import zstd

    f = mcap_file(ours)
    raw = f.read_bytes()
    with f.open('rb') as fh:
        chunks = [r for r in StreamReader(fh, emit_chunks=True).records
                  if type(r).__name__ == 'Chunk']
    for at, c in zip(chunk_offsets(f), chunks, strict=True):
        op, n, t0, t1, size, crc = struct.unpack_from('<BQQQQI', raw, at)
        assert op == 0x06 and (t0, t1, size, crc) == (c.message_start_time, c.message_end_time,
                                                      c.uncompressed_size, c.uncompressed_crc)
        assert zlib.crc32(zstd.decompress(c.data)) == crc
