#!/usr/bin/env python3
"""Writes the seed corpus of the ros_messages fuzz target (fuzz/corpus/ros_messages/).

The encoding is described in fuzz/ros_messages_entry.cpp: a configuration byte, then records
of a kind byte and a mask byte (a clear mask keeps every field of the message nominal: the
UAV hovering above the pad of a boat at rest). Run from the repository's root:
    python3 fuzz/make_ros_messages_corpus.py
"""
import os
import struct

ODOMETRY, FIX, FIX_VELOCITY, USV_IMU, APRILTAG, UVDAR, RANGE, UAV_IMU, THRUST, CYCLE = range(10)
# value() tags
NOMINAL, PERTURB_MM, SCALE, MICRO, CENTI, FLOAT, DOUBLE, EDGE = range(8)
# indices into kEdgeValues
EDGE_NAN, EDGE_INF, EDGE_MAX, EDGE_1E300 = 4, 6, 8, 13


def config(method=0, origin=0, wall_time=False):
    """method 0 the scenario's (mpc-faa), 1 mpc-nofaa, 2 mpc-ne; origin 0 Prague, 1 (0, 0),
    2 near the south pole."""
    return bytes([method + 3 * origin + 9 * (1 if wall_time else 0)])


def msg(kind, mask=0, fields=b""):
    return bytes([kind, mask]) + fields


def cycle(landing_requested=True, armed=True, tick=0, fields=b""):
    mask = (0 if landing_requested else 1) | (0 if armed else 2) | (tick << 2)
    return bytes([CYCLE, mask]) + fields


def edge(i):
    return bytes([EDGE, i])


def i16(v):
    return struct.pack("<h", v)


def stamp_offset_ms(ms, frame_mode=0):
    """A header group: the nominal stamp moved by ms, the frame by mode (0 the nominal)."""
    return bytes([0]) + i16(ms) + bytes([frame_mode])


def ticks(n, every=None, **kw):
    """n cycles of nominal messages; every maps a kind to its period in cycles."""
    every = every or {}
    out = b""
    for k in range(n):
        for kind in (ODOMETRY, FIX, FIX_VELOCITY, USV_IMU, APRILTAG, UVDAR, RANGE, UAV_IMU, THRUST):
            if k % every.get(kind, 1) == 0:
                out += msg(kind)
        out += cycle(**kw)
    return out


RATES = {FIX: 10, FIX_VELOCITY: 10, APRILTAG: 3, UVDAR: 2}


def refused():
    """Nominal cycles, then one message refused per check, and odd cycle times."""
    out = ticks(5, RATES)
    # odometry: z NaN (vec3 mode 1: one component)
    out += msg(ODOMETRY, 1 << 2, bytes([1, 2]) + edge(EDGE_NAN))
    # odometry: a frame of 5 bytes that is not the world's
    out += msg(ODOMETRY, 1 << 0, stamp_offset_ms(0, 7) + bytes([5]) + b"world")
    # odometry: 2 s old
    out += msg(ODOMETRY, 1 << 0, stamp_offset_ms(-2000))
    # odometry: pose covariance "not provided" (-1 first)
    out += msg(ODOMETRY, 1 << 4, bytes([4]))
    # odometry: the quaternion scaled by 2
    out += msg(ODOMETRY, 1 << 3, bytes([2, SCALE]) + i16(200))
    # GNSS fix: no fix (status -1), then latitude 91
    out += msg(FIX, 1 << 1, bytes([0xFF]))
    out += msg(FIX, 1 << 2, bytes([CENTI]) + struct.pack("<i", 9100))
    # USV IMU: from the future
    out += msg(USV_IMU, 1 << 0, stamp_offset_ms(500))
    # AprilTag in the world frame
    out += msg(APRILTAG, 1 << 0, stamp_offset_ms(0, 1))
    # range: +Inf (no return), then NaN
    out += msg(RANGE, 1 << 3, edge(EDGE_INF))
    out += msg(RANGE, 1 << 3, edge(EDGE_NAN))
    # thrust: negative
    out += msg(THRUST, 1 << 1, bytes([SCALE]) + i16(-100))
    out += cycle()
    out += cycle(tick=1, fields=edge(EDGE_NAN))  # a NaN cycle time
    out += cycle(tick=3, fields=struct.pack("<b", -100))  # backwards
    out += ticks(3, RATES)
    return out


SEEDS = {
    "hover-mpc-faa.bin": config() + ticks(48, RATES),
    "hover-mpc-nofaa-equator.bin": config(method=1, origin=1) + ticks(40, RATES),
    "hover-mpc-ne-wall-time.bin": config(method=2, wall_time=True) + ticks(40, RATES),
    "every-message-every-cycle.bin": config(origin=2) + ticks(24),
    "idle-then-landing.bin": config()
    + ticks(10, RATES, landing_requested=False, armed=False)
    + ticks(20, RATES),
    "refused-messages.bin": config() + refused(),
}


def main():
    root = os.path.dirname(os.path.abspath(__file__))
    d = os.path.join(root, "corpus", "ros_messages")
    os.makedirs(d, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
