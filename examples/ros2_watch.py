"""Watch the tiltpad ROS 2 node with rclpy: a line per second with the journal, the pad tilts and
the film's health, and a speed command after a few seconds.

    cargo run --release --features ros2 -- ros2 examples/five-pad-lbp.json --real-time-factor 0.25 &
    python examples/ros2_watch.py            # rclpy from tests/python/requirements-ros2.txt

(The nonlinear model runs at about 0.3 x real time on this bearing; ask for what it can keep up
with, or use --as-fast-as-possible, and give use_sim_time nodes the /clock it publishes.)
"""
import math
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

rclpy.init()
node = Node("tiltpad_watch")
latest = {}
node.create_subscription(JointState, "/tiltpad/pads", lambda m: latest.__setitem__("pads", m), qos_profile_sensor_data)
node.create_subscription(PointStamped, "/tiltpad/journal/position", lambda m: latest.__setitem__("journal", m),
                         qos_profile_sensor_data)
node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: latest.__setitem__("diag", m), 10)
speed = node.create_publisher(Float64, "/tiltpad/cmd/speed", 10)
start, commanded = time.time(), False
try:
    while rclpy.ok():
        t_end = time.time() + 1.0
        while time.time() < t_end:
            rclpy.spin_once(node, timeout_sec=0.1)
        if "pads" not in latest:
            print("waiting for /tiltpad/pads ...")
            continue
        pads, j = latest["pads"], latest.get("journal")
        d = latest.get("diag")
        level = "?" if d is None else ["OK", "WARN", "ERROR", "STALE"][d.status[0].level[0] if isinstance(d.status[0].level, bytes) else d.status[0].level]
        t = pads.header.stamp.sec + 1e-9 * pads.header.stamp.nanosec
        tilts = " ".join(f"{math.degrees(p) * 1e3:7.2f}" for p in pads.position)
        xy = f"({j.point.x * 1e6:6.2f}, {j.point.y * 1e6:6.2f}) um" if j else ""
        print(f"t = {t:10.3f} s  journal {xy}  tilts [mdeg] {tilts}  pivot loads [kN] "
              f"{' '.join(f'{e / 1e3:5.2f}' for e in pads.effort)}  {level}")
        if not commanded and time.time() - start > 5:
            speed.publish(Float64(data=8000 * math.pi / 30))
            print("commanded 8000 rpm")
            commanded = True
except (KeyboardInterrupt, ExternalShutdownException):
    pass
