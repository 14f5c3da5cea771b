#!/usr/bin/env python3
"""MCAP fixtures beside the `rosbags` ones (scripts/make_bags.py), written by the `mcap`
package (another writer than rosbags):

- imu_lz4.mcap, imu_zstd.mcap: the messages of imu_mcap/imu_mcap.mcap rewritten with
  lz4- and zstd-compressed chunks (small chunks, so there are several).
- damaged_lz4_string.mcap: inside an lz4-compressed chunk, a channel record whose topic
  string declares 0xF0000000 bytes in a record of a few dozen. A reader that reserves a
  declared length before checking it against its record asks for 3.75 GiB from a file of
  251 bytes. With --sound the same file with the true length (one channel, no messages), to
  check this writer itself.

With --seeds, the bag fuzz target's MCAP seeds instead: the first 20 messages with lz4 and
with zstd chunks, behind the target's format byte (2: MCAP).

    pip install mcap zstandard lz4
    python3 scripts/make_mcap_variants.py tests/data/bags
    python3 scripts/make_mcap_variants.py tests/data/bags --seeds fuzz/corpus/bag
"""
import struct
import sys
from pathlib import Path

import lz4.frame
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

MAGIC = b"\x89MCAP0\r\n"


def recompress(src, out, compression, limit=None, chunk_size=16 * 1024, prefix=b""):
    with open(src, "rb") as f, open(out, "wb") as g:
        g.write(prefix)
        reader = make_reader(f)
        w = Writer(g, chunk_size=chunk_size, compression=compression)
        w.start(profile="ros2", library="allan-studio fixture")
        schemas, channels = {}, {}
        for n, (schema, channel, message) in enumerate(reader.iter_messages(log_time_order=False)):
            if n == limit:
                break
            if schema.id not in schemas:
                schemas[schema.id] = w.register_schema(schema.name, schema.encoding, schema.data)
            if channel.id not in channels:
                channels[channel.id] = w.register_channel(
                    channel.topic, channel.message_encoding, schemas[schema.id], channel.metadata
                )
            w.add_message(
                channels[channel.id], message.log_time, message.data, message.publish_time,
                message.sequence,
            )
        w.finish()


def string(s, declared=None):
    b = s.encode()
    return struct.pack("<I", len(b) if declared is None else declared) + b


def record(op, body):
    return struct.pack("<BQ", op, len(body)) + body


def damaged(out, sound):
    schema = record(
        0x03,
        struct.pack("<H", 1) + string("sensor_msgs/msg/Imu") + string("ros2msg")
        + struct.pack("<I", 0),
    )
    topic = string("/imu0", None if sound else 0xF000_0000)
    channel = record(0x04, struct.pack("<HH", 1, 1) + topic + string("cdr") + struct.pack("<I", 0))
    inner = schema + channel
    packed = lz4.frame.compress(inner)
    chunk = record(
        0x06,
        struct.pack("<QQQI", 0, 0, len(inner), 0) + string("lz4") + struct.pack("<Q", len(packed))
        + packed,
    )
    data = (
        MAGIC
        + record(0x01, string("ros2") + string("allan-studio fixture"))
        + chunk
        + record(0x0F, struct.pack("<I", 0))
        + record(0x02, struct.pack("<QQI", 0, 0, 0))
        + MAGIC
    )
    out.write_bytes(data)


def main():
    out = Path(sys.argv[1])
    if "--sound" in sys.argv[2:]:
        damaged(out, True)
        return
    src = out / "imu_mcap" / "imu_mcap.mcap"
    if "--seeds" in sys.argv[2:]:
        seeds = Path(sys.argv[sys.argv.index("--seeds") + 1])
        for name, kind in [("lz4", CompressionType.LZ4), ("zstd", CompressionType.ZSTD)]:
            recompress(src, seeds / f"mcap_{name}.seed", kind, 20, 1024, b"\x02")
        return
    recompress(src, out / "imu_lz4.mcap", CompressionType.LZ4)
    recompress(src, out / "imu_zstd.mcap", CompressionType.ZSTD)
    damaged(out / "damaged_lz4_string.mcap", False)


if __name__ == "__main__":
    main()
