"""Real ROS 2 peers for the tiltpad node: rclpy (Jazzy, rmw_fastrtps), cyclonedds and rosbags.
Run by tests/ros2_node.rs; prints one JSON line with the results and exits 0, or exits 1 with the
reason. Discovery is on loopback only; the domain comes from ROS_DOMAIN_ID.

usage: ros2_peer.py serde SAMPLES.json | state NS BAG_DIR | refusals NS | collapse NS | cyclone NS
"""
import json
import math
import os
import sys
import time


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


def done(result):
    print(json.dumps(result), flush=True)
    sys.exit(0)


mode = sys.argv[1]

if mode == "serde":
    # Byte-exact: rosbags reads our CDR into the values we meant and writes the same bytes back.
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    samples = json.load(open(sys.argv[2]))

    def same(a, b, path):
        if isinstance(b, dict):
            for k, v in b.items():
                same(getattr(a, k), v, f"{path}.{k}")
        elif isinstance(b, list):
            a = list(a)
            if len(a) != len(b):
                fail(f"{path}: {len(a)} elements, expected {len(b)}")
            for i, (x, y) in enumerate(zip(a, b)):
                same(x, y, f"{path}[{i}]")
        elif isinstance(b, float) or isinstance(a, float):
            if float(a) != float(b):
                fail(f"{path}: {a!r} != {b!r}")
        elif a != b:
            fail(f"{path}: {a!r} != {b!r}")

    checked = []
    for typename, s in samples.items():
        raw = bytes.fromhex(s["cdr"])
        msg = ts.deserialize_cdr(raw, typename)
        same(msg, s["value"], typename)
        again = bytes(ts.serialize_cdr(msg, typename))
        if again != raw:
            fail(f"{typename}: rosbags writes {again.hex()} for our {raw.hex()}")
        checked.append(f"{typename} ({len(raw)} bytes)")
    done({"checked": checked})

if mode == "cyclone":
    from dataclasses import dataclass

    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.idl import IdlStruct
    from cyclonedds.idl.types import float64, int32, sequence, uint32
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    @dataclass
    class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
        sec: int32
        nanosec: uint32

    @dataclass
    class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
        stamp: Time
        frame_id: str

    @dataclass
    class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
        header: Header
        name: sequence[str]
        position: sequence[float64]
        velocity: sequence[float64]
        effort: sequence[float64]

    @dataclass
    class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
        x: float64
        y: float64
        z: float64

    @dataclass
    class PointStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PointStamped_"):
        header: Header
        point: Point

    @dataclass
    class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
        x: float64
        y: float64
        z: float64

    @dataclass
    class Wrench(IdlStruct, typename="geometry_msgs::msg::dds_::Wrench_"):
        force: Vector3
        torque: Vector3

    @dataclass
    class WrenchStamped(IdlStruct, typename="geometry_msgs::msg::dds_::WrenchStamped_"):
        header: Header
        wrench: Wrench

    ns = sys.argv[2]
    dp = DomainParticipant(int(os.environ["ROS_DOMAIN_ID"]))
    qos = Qos(Policy.Reliability.Reliable(0), Policy.Durability.TransientLocal, Policy.History.KeepLast(10))
    readers = {name: DataReader(dp, Topic(dp, f"rt{ns}/{name}", ty), qos=qos)
               for name, ty in [("pads", JointState), ("journal/position", PointStamped), ("bearing_force", WrenchStamped)]}
    got, t0 = {name: [] for name in readers}, time.time()
    while time.time() - t0 < 30 and min(len(v) for v in got.values()) < 20:
        for name, r in readers.items():
            got[name] += r.take(N=50)
        time.sleep(0.05)
    counts = {name: len(v) for name, v in got.items()}
    if min(counts.values()) < 20:
        fail(f"cyclonedds received {counts} samples in 30 s")
    last = got["pads"][-1]
    if list(last.name)[:1] != ["pad_1"] or not all(math.isfinite(v) for v in last.position):
        fail(f"bad sample {last}")
    fx = got["bearing_force"][-1].wrench.force.x
    if not (fx < 0 and got["journal/position"][-1].point.x > 0):
        fail(f"the film must push back against the load: force {fx}, journal {got['journal/position'][-1]}")
    done({"samples": counts, "names": list(last.name), "frame": last.header.frame_id, "force_x": fx})

import rclpy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import PointStamped, Vector3, WrenchStamped  # noqa: E402
from rcl_interfaces.msg import Log  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.qos import QoSDurabilityPolicy, QoSProfile, QoSReliabilityPolicy, qos_profile_sensor_data  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

ns = sys.argv[2]
rclpy.init()
peer = Node("tiltpad_test_peer")
reliable = QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE)
latched = QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)


def spin_until(cond, timeout):
    t0 = time.time()
    while time.time() - t0 < timeout:
        rclpy.spin_once(peer, timeout_sec=0.05)
        if cond():
            return True
    return False


expected = {
    f"{ns}/pads": "sensor_msgs/msg/JointState",
    f"{ns}/journal/position": "geometry_msgs/msg/PointStamped",
    f"{ns}/journal/velocity": "geometry_msgs/msg/Vector3Stamped",
    f"{ns}/bearing_force": "geometry_msgs/msg/WrenchStamped",
    f"{ns}/cmd/speed": "std_msgs/msg/Float64",
    f"{ns}/cmd/external_force": "geometry_msgs/msg/Vector3",
    f"{ns}/cmd/static_load": "geometry_msgs/msg/Vector3",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/clock": "rosgraph_msgs/msg/Clock",
}


def graph_ok():
    nodes = peer.get_node_names_and_namespaces()
    topics = dict(peer.get_topic_names_and_types())
    return ("bearing", ns) in nodes and all(t in topics and ty in topics[t] for t, ty in expected.items())


if not spin_until(graph_ok, 30):
    fail(f"graph: nodes {peer.get_node_names_and_namespaces()}, topics {peer.get_topic_names_and_types()}")

received = {"pads": [], "position": [], "force": [], "diagnostics": [], "clock": [], "rosout": []}
raw_pads = []
peer.create_subscription(JointState, f"{ns}/pads", received["pads"].append, qos_profile_sensor_data)
peer.create_subscription(JointState, f"{ns}/pads", lambda m: raw_pads.append((time.time_ns(), m)), latched, raw=True)
peer.create_subscription(PointStamped, f"{ns}/journal/position", received["position"].append, reliable)
peer.create_subscription(WrenchStamped, f"{ns}/bearing_force", received["force"].append, latched)
peer.create_subscription(DiagnosticArray, "/diagnostics", received["diagnostics"].append, reliable)
peer.create_subscription(Clock, "/clock", received["clock"].append, qos_profile_sensor_data)
peer.create_subscription(Log, "/rosout", received["rosout"].append, QoSProfile(depth=100, reliability=QoSReliabilityPolicy.RELIABLE,
                                                                          durability=QoSDurabilityPolicy.TRANSIENT_LOCAL))
speed_pub = peer.create_publisher(Float64, f"{ns}/cmd/speed", reliable)
force_pub = peer.create_publisher(Vector3, f"{ns}/cmd/external_force", reliable)
load_pub = peer.create_publisher(Vector3, f"{ns}/cmd/static_load", reliable)
if not spin_until(lambda: len(received["pads"]) >= 20 and len(received["position"]) >= 20, 30):
    fail(f"in 30 s: {len(received['pads'])} pad and {len(received['position'])} journal samples")


def diag_values(d):
    s = d.status[0]
    level = s.level[0] if isinstance(s.level, (bytes, bytearray)) else int(s.level)  # IDL byte
    return level, s.message, {kv.key: kv.value for kv in s.values}


if mode == "state":
    pads = received["pads"][-1]
    if pads.name[0] != "pad_1" or len(pads.position) != len(pads.name) or pads.header.frame_id != "tiltpad_bearing":
        fail(f"JointState {pads}")
    x_before = sum(p.point.x for p in received["position"][-10:]) / 10
    spin_until(lambda: speed_pub.get_subscription_count() > 0, 10)
    target = 900.0
    speed_pub.publish(Float64(data=target))

    def followed():
        return any(abs(float(diag_values(d)[2].get("speed [rad/s]", "nan")) - target) < 1e-6 for d in received["diagnostics"])

    if not spin_until(followed, 30):
        fail(f"diagnostics never showed the commanded speed: {[diag_values(d) for d in received['diagnostics'][-3:]]}")
    n0 = len(received["position"])
    spin_until(lambda: len(received["position"]) >= n0 + 30, 30)
    x_after = sum(p.point.x for p in received["position"][-10:]) / 10
    if not x_after < x_before:
        fail(f"the journal did not rise with the speed: x {x_before:.4e} -> {x_after:.4e} m")
    # /clock and header stamps advance together.
    clocks = [c.clock.sec + 1e-9 * c.clock.nanosec for c in received["clock"]]
    if len(clocks) < 10 or any(b < a for a, b in zip(clocks, clocks[1:])):
        fail(f"/clock: {clocks[:5]} ...")
    levels = {diag_values(d)[0] for d in received["diagnostics"]}
    # Power loss and flows: a positive power, and the film's mass balance inlet = side + outlet
    # (up to the squeeze of a journal in motion).
    kv = diag_values(received["diagnostics"][-1])[2]
    try:
        power, inlet, side, outlet = (float(kv[k]) for k in ("power_loss [W]", "inlet_flow [m3/s]", "side_flow [m3/s]", "outlet_flow [m3/s]"))
    except (KeyError, ValueError) as e:
        fail(f"diagnostics lack the power loss and flows ({e}): {kv}")
    if not (power > 0 and inlet > 0 and abs(inlet - side - outlet) < 0.05 * inlet):
        fail(f"power loss / flows implausible: {kv}")
    # A short rosbag2 of the raw samples, read back with rosbags.
    from pathlib import Path

    from rosbags.rosbag2 import Reader, Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    bag = Path(sys.argv[3])
    with Writer(bag, version=9) as w:
        conn = w.add_connection(f"{ns}/pads", "sensor_msgs/msg/JointState", typestore=ts)
        for stamp, raw in raw_pads:
            w.write(conn, stamp, raw)
    with Reader(bag) as r:
        back = [ts.deserialize_cdr(raw, c.msgtype) for c, _, raw in r.messages()]
    if len(back) != len(raw_pads) or len(back) < 20 or list(back[-1].name) != list(pads.name):
        fail(f"rosbag2: wrote {len(raw_pads)}, read {len(back)}")
    done({
        "pads": len(received["pads"]), "journal": len(received["position"]), "force": len(received["force"]),
        "clock": len(clocks), "diagnostic_levels": sorted(levels), "x_before": x_before, "x_after": x_after,
        "bag_messages": len(back), "speed_logged": any("speed set to" in m.msg for m in received["rosout"]),
        "effort": [float(e) for e in pads.effort],
    })

if mode == "refusals":
    spin_until(lambda: speed_pub.get_subscription_count() > 0 and force_pub.get_subscription_count() > 0, 10)
    speed_pub.publish(Float64(data=float("nan")))
    speed_pub.publish(Float64(data=-10.0))
    force_pub.publish(Vector3(x=1.0, y=2.0, z=3.0))
    force_pub.publish(Vector3(x=float("inf"), y=0.0, z=0.0))
    # Finite but past the core's limits (the FMU's and Python's too): a surface speed of 200 m/s,
    # a specific load of 50 MPa.
    speed_pub.publish(Float64(data=1e300))
    force_pub.publish(Vector3(x=1e12, y=0.0, z=0.0))

    def refusals():
        return sum("refused" in m.msg and m.level == 30 for m in received["rosout"])

    if not spin_until(lambda: refusals() >= 6, 30):
        fail(f"rosout: {[m.msg for m in received['rosout']]}")
    n0 = len(received["pads"])
    if not spin_until(lambda: len(received["pads"]) >= n0 + 10, 30):
        fail("the node stopped publishing after the refused commands")
    levels = [diag_values(d)[0] for d in received["diagnostics"]]
    # Runtime settings are ROS parameters: the rate sets the simulated time between samples.
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(peer, f"{ns}/bearing")
    if not client.wait_for_services(timeout_sec=20):
        fail("no parameter services on the node")

    def set_rate(value):
        fut = client.set_parameters([Parameter("rate", Parameter.Type.DOUBLE, value)])
        rclpy.spin_until_future_complete(peer, fut, timeout_sec=10)
        return fut.result().results[0]

    bad = set_rate(-1.0)
    good = set_rate(25.0)
    if bad.successful or not good.successful:
        fail(f"set rate: -1 -> {bad}, 25 -> {good}")
    n0 = len(received["pads"])
    spin_until(lambda: len(received["pads"]) >= n0 + 15, 30)
    stamps = [p.header.stamp.sec + 1e-9 * p.header.stamp.nanosec for p in received["pads"][-8:]]
    gaps = [round(b - a, 6) for a, b in zip(stamps, stamps[1:])]
    if not all(abs(g - 0.04) < 1e-6 for g in gaps):
        fail(f"after rate = 25 Hz the samples are {gaps} s apart")
    done({"refusals": refusals(), "still_publishing": True, "levels": sorted(set(levels)),
          "rate_refused": bad.reason, "gaps_after_rate_25": gaps[:3]})

if mode == "collapse":
    # Stop the shaft: without rotation the films carry the load by squeeze alone, and the journal
    # sinks until the film reaches the stop limit (about 50 ms of simulated time). (A static load
    # large enough to close a running film is beyond the 50 MPa the node accepts.)
    spin_until(lambda: speed_pub.get_subscription_count() > 0, 10)
    speed_pub.publish(Float64(data=0.0))

    def error_seen():
        return any(diag_values(d)[0] == 2 for d in received["diagnostics"])

    if not spin_until(error_seen, 60):
        fail(f"no ERROR diagnostic: {[diag_values(d)[:2] for d in received['diagnostics'][-3:]]}")
    err = next(diag_values(d) for d in received["diagnostics"] if diag_values(d)[0] == 2)
    # Still alive: the ERROR keeps being published.
    n0 = len(received["diagnostics"])
    if not spin_until(lambda: len(received["diagnostics"]) >= n0 + 2, 10):
        fail("the node went quiet after the collapse")
    done({"message": err[1], "min_film": err[2].get("min_film_thickness [m]")})

fail(f"unknown mode {mode}")
