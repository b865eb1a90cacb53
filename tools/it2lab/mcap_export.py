"""A run's LCM log as an MCAP file that Foxglove opens, and as a ROS 2 bag
(MCAP storage) that ROS 2 tools and RViz read (docs/viewers.md).

  it2 mcap LOG --out FILE.mcap [--ros2 DIR]
        [--map MAP] [--range-origin centre|surface]

Foxglove MCAP, Foxglove's schemas (foxglove-sdk):
  /scan          LaserScan, 15 beams over -90..+90 deg, in base_link
  /tf            FrameTransforms, map -> base_link from the pose
  /map           SceneUpdate: the obstacles, the walls and the goal (once)
  /it2/command   JSON: seq, episode, step, action, the five Q values, the
                 reward, the wheel speeds
  /it2/episode   JSON: each episode's start and end
ROS 2 bag (rosbags): /scan sensor_msgs/msg/LaserScan, /cmd_vel
geometry_msgs/msg/Twist, /odom nav_msgs/msg/Odometry, /tf
tf2_msgs/msg/TFMessage.

Time is the run's simulated time (utime, from 0): a lockstep run has no
wall clock worth keeping, and simulated time never goes back. Each frame,
pose and command is written once (resends and the done frame dropped);
messages of another run on the same URL are left out, as it2 render
does. MAP defaults to the one beside the log (LOG.json, it2 log).
Exit status: 0, 1 on an unreadable log, 2 on bad usage.
"""
import argparse
import json
import math
import os
import sys

from it2lab.common import cli, geometry, lcmwire, robot
from it2lab.common.extras import Missing

try:
    import numpy as np
except ModuleNotFoundError as e:    # `it2 mcap --help` without the mcap extra
    np = Missing(e)

EVENT_KINDS = {0: "start", 1: "goal", 2: "collision", 3: "timeout", 4: "aborted"}
FAN = math.radians(robot.BEAM_FAN_DEG) / 2.0


class Run:
    """The messages of the log's first run, each once, in seq order."""

    def __init__(self):
        self.frames, self.poses, self.commands, self.events = {}, {}, {}, []
        self.run_id = None


def read_log(path):
    import lcm
    from it2nav import episode_event_t, motor_command_t, robot_pose_t, sensor_frame_t
    types = {"IT2_SENSORS": sensor_frame_t, "IT2_POSE": robot_pose_t,
             "IT2_MOTORS": motor_command_t, "IT2_EPISODE": episode_event_t}
    run = Run()
    seen_events = set()
    for ev in lcm.EventLog(path, "r"):
        t = types.get(ev.channel)
        if t is None:
            continue
        try:
            m = lcmwire.open_msg(t, ev.data)
        except lcmwire.Dropped:
            continue
        if ev.channel != "IT2_MOTORS":
            run.run_id = m.run_id if run.run_id is None else run.run_id
        if m.run_id != run.run_id:
            continue
        if ev.channel == "IT2_SENSORS" and not m.done:
            run.frames.setdefault(m.seq, m)
        elif ev.channel == "IT2_POSE":
            run.poses.setdefault(m.seq, m)
        elif ev.channel == "IT2_MOTORS" and not m.claim and m.seq >= 0:
            run.commands.setdefault(m.seq, m)
        elif ev.channel == "IT2_EPISODE" and m.seq not in seen_events:
            seen_events.add(m.seq)
            run.events.append(m)
    run.events.sort(key=lambda e: e.seq)
    # A pose belongs to a step only with its frame (the done frame's repeats the last).
    run.poses = {s: p for s, p in run.poses.items() if s in run.frames}
    return run


def ns(utime):
    return int(utime) * 1000


def quaternion_z(theta):
    return 0.0, 0.0, math.sin(theta / 2.0), math.cos(theta / 2.0)


def scan_ranges(frame, origin):
    """Ranges from the robot's centre, where the beams start."""
    off = geometry.origin_offset(origin)
    return [float(r) + off for r in frame.ranges_m]


def command_doc(c, frame):
    return {"seq": c.seq, "episode": frame.episode if frame else None,
            "step": frame.step if frame else None, "action": c.action, "q": list(c.q),
            "reward": c.reward, "left_mps": c.left_mps, "right_mps": c.right_mps}


def event_doc(e):
    return {"seq": e.seq, "kind": EVENT_KINDS.get(e.kind, str(e.kind)), "episode": e.episode,
            "eval": e.eval, "steps": e.steps, "reward": e.reward, "sim_time_s": e.sim_time_s}


# ---------------------------------------------------------------- Foxglove

def scene(m, fx):
    """The map as one SceneUpdate: obstacles grey, the border dark, the goal green."""
    M = fx
    grey, dark, green = M.Color(r=0.55, g=0.55, b=0.6, a=1.0), M.Color(r=0.2, g=0.2, b=0.2, a=1.0), \
        M.Color(r=0.1, g=0.75, b=0.2, a=0.8)
    ident = M.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
    lines, cylinders = [], []
    for shape in m.obstacles:
        if isinstance(shape, geometry.Circle):
            (cx, cy), r = shape.centre, shape.r
            cylinders.append(M.CylinderPrimitive(
                pose=M.Pose(position=M.Vector3(x=cx, y=cy, z=0.25), orientation=ident),
                size=M.Vector3(x=2 * r, y=2 * r, z=0.5), bottom_scale=1.0, top_scale=1.0,
                color=grey))
        else:
            pts = [M.Point3(x=x, y=y, z=0.0) for x, y in shape.points]
            lines.append(M.LinePrimitive(type=M.LinePrimitiveLineType.LineLoop,
                                         pose=M.Pose(position=M.Vector3(x=0.0, y=0.0, z=0.0),
                                                     orientation=ident),
                                         thickness=0.05, scale_invariant=False, points=pts,
                                         color=grey))
    border = [M.Point3(x=x, y=y, z=0.0) for x, y in ((0, 0), (m.width, 0), (m.width, m.height),
                                                   (0, m.height))]
    lines.append(M.LinePrimitive(type=M.LinePrimitiveLineType.LineLoop,
                                 pose=M.Pose(position=M.Vector3(x=0.0, y=0.0, z=0.0),
                                             orientation=ident),
                                 thickness=0.08, scale_invariant=False, points=border, color=dark))
    gx, gy = m.goal
    cylinders.append(M.CylinderPrimitive(
        pose=M.Pose(position=M.Vector3(x=gx, y=gy, z=0.01), orientation=ident),
        size=M.Vector3(x=2 * robot.GOAL_RADIUS_M, y=2 * robot.GOAL_RADIUS_M, z=0.02),
        bottom_scale=1.0, top_scale=1.0, color=green))
    entity = M.SceneEntity(timestamp=M.Timestamp(sec=0, nsec=0), frame_id="map", id="map",
                           frame_locked=False, lines=lines, cylinders=cylinders)
    return M.SceneUpdate(entities=[entity])


COMMAND_SCHEMA = {"title": "it2nav.Command", "type": "object", "properties": {
    "seq": {"type": "integer"}, "episode": {"type": "integer"}, "step": {"type": "integer"},
    "action": {"type": "integer"}, "q": {"type": "array", "items": {"type": "number"}},
    "reward": {"type": "number"}, "left_mps": {"type": "number"}, "right_mps": {"type": "number"}}}
EPISODE_SCHEMA = {"title": "it2nav.Episode", "type": "object", "properties": {
    "seq": {"type": "integer"}, "kind": {"type": "string"}, "episode": {"type": "integer"},
    "eval": {"type": "integer"}, "steps": {"type": "integer"}, "reward": {"type": "number"},
    "sim_time_s": {"type": "number"}}}


class Channels:
    """The five Foxglove channels of a run in one context (a file's, or the
    live server's)."""

    def __init__(self, ctx, origin):
        import foxglove
        import foxglove.messages as M
        from foxglove.channels import FrameTransformsChannel, LaserScanChannel, SceneUpdateChannel

        def json_channel(topic, schema):
            return foxglove.Channel(topic, context=ctx, message_encoding="json",
                                    schema=foxglove.Schema(name=schema["title"],
                                                           encoding="jsonschema",
                                                           data=json.dumps(schema).encode()))
        self.M, self.origin = M, origin
        self.scan = LaserScanChannel("/scan", context=ctx)
        self.tf = FrameTransformsChannel("/tf", context=ctx)
        self.map = SceneUpdateChannel("/map", context=ctx)
        self.command = json_channel("/it2/command", COMMAND_SCHEMA)
        self.episode = json_channel("/it2/episode", EPISODE_SCHEMA)
        self.counts = {"/scan": 0, "/tf": 0, "/map": 0, "/it2/command": 0, "/it2/episode": 0}

    def stamp(self, t_ns):
        return self.M.Timestamp(sec=int(t_ns // 1000000000), nsec=int(t_ns % 1000000000))

    def log_map(self, m, t_ns):
        self.map.log(scene(m, self.M), log_time=t_ns)
        self.counts["/map"] += 1

    def log_frame(self, f, t_ns):
        M = self.M
        self.scan.log(M.LaserScan(timestamp=self.stamp(t_ns), frame_id="base_link",
                                  pose=M.Pose(position=M.Vector3(x=0.0, y=0.0, z=0.0),
                                              orientation=M.Quaternion(x=0.0, y=0.0, z=0.0,
                                                                       w=1.0)),
                                  start_angle=-FAN, end_angle=FAN,
                                  ranges=scan_ranges(f, self.origin), intensities=[]),
                      log_time=t_ns)
        self.counts["/scan"] += 1

    def log_pose(self, p, t_ns):
        M = self.M
        qx, qy, qz, qw = quaternion_z(p.theta_rad)
        self.tf.log(M.FrameTransforms(transforms=[M.FrameTransform(
            timestamp=self.stamp(t_ns), parent_frame_id="map", child_frame_id="base_link",
            translation=M.Vector3(x=p.x_m, y=p.y_m, z=0.0),
            rotation=M.Quaternion(x=qx, y=qy, z=qz, w=qw))]), log_time=t_ns)
        self.counts["/tf"] += 1

    def log_command(self, c, f, t_ns):
        self.command.log(command_doc(c, f), log_time=t_ns)
        self.counts["/it2/command"] += 1

    def log_event(self, e, t_ns):
        self.episode.log(event_doc(e), log_time=t_ns)
        self.counts["/it2/episode"] += 1


def to_foxglove(run, m, origin, out):
    import foxglove
    ctx = foxglove.Context()
    writer = foxglove.open_mcap(out, allow_overwrite=True, context=ctx)
    ch = Channels(ctx, origin)
    ch.log_map(m, 0)
    # Frames and events in simulated time; an event before the frame it precedes.
    items = [(f.utime, 1, s) for s, f in run.frames.items()]
    items += [(e.utime, 0, e.seq) for e in run.events]
    events = {e.seq: e for e in run.events}
    for t, kind, key in sorted(items):
        if kind == 0:
            ch.log_event(events[key], ns(t))
            continue
        f = run.frames[key]
        if key in run.poses:
            ch.log_pose(run.poses[key], ns(t))
        ch.log_frame(f, ns(t))
        if key in run.commands:
            ch.log_command(run.commands[key], f, ns(t))
    writer.close()
    return ch.counts


# ---------------------------------------------------------------- ROS 2

def to_ros2(run, origin, out):
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_HUMBLE)
    T = ts.types
    Time = T["builtin_interfaces/msg/Time"]
    Header = T["std_msgs/msg/Header"]
    Vec = T["geometry_msgs/msg/Vector3"]
    Quat = T["geometry_msgs/msg/Quaternion"]

    def header(utime, frame):
        return Header(stamp=Time(sec=int(utime // 1000000), nanosec=int(utime % 1000000) * 1000),
                      frame_id=frame)

    counts = {"/scan": 0, "/cmd_vel": 0, "/odom": 0, "/tf": 0}
    step = 2 * FAN / (robot.BEAMS - 1)
    with Writer(out, version=8, storage_plugin=StoragePlugin.MCAP) as w:
        topics = {
            "/scan": w.add_connection("/scan", "sensor_msgs/msg/LaserScan", typestore=ts),
            "/cmd_vel": w.add_connection("/cmd_vel", "geometry_msgs/msg/Twist", typestore=ts),
            "/odom": w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=ts),
            "/tf": w.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=ts),
        }

        def put(topic, msg, t, name):
            w.write(topics[topic], ns(t), ts.serialize_cdr(msg, name))
            counts[topic] += 1

        for s in sorted(run.frames):
            f, p, c = run.frames[s], run.poses.get(s), run.commands.get(s)
            scan = T["sensor_msgs/msg/LaserScan"](
                header=header(f.utime, "base_link"), angle_min=-FAN, angle_max=FAN,
                angle_increment=step, time_increment=0.0, scan_time=robot.DT_S,
                range_min=0.0, range_max=float(f.range_max_m) + geometry.origin_offset(origin),
                ranges=np.array(scan_ranges(f, origin), dtype="float32"),
                intensities=np.array([], dtype="float32"))
            put("/scan", scan, f.utime, "sensor_msgs/msg/LaserScan")
            if p is not None:
                qx, qy, qz, qw = quaternion_z(p.theta_rad)
                pose = T["geometry_msgs/msg/Pose"](
                    position=T["geometry_msgs/msg/Point"](x=p.x_m, y=p.y_m, z=0.0),
                    orientation=Quat(x=qx, y=qy, z=qz, w=qw))
                twist = T["geometry_msgs/msg/Twist"](linear=Vec(x=p.v_mps, y=0.0, z=0.0),
                                                     angular=Vec(x=0.0, y=0.0, z=p.omega_radps))
                cov = np.zeros(36, dtype="float64")
                odom = T["nav_msgs/msg/Odometry"](
                    header=header(p.utime, "map"), child_frame_id="base_link",
                    pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=cov),
                    twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=cov))
                put("/odom", odom, p.utime, "nav_msgs/msg/Odometry")
                tfm = T["tf2_msgs/msg/TFMessage"](transforms=[T["geometry_msgs/msg/TransformStamped"](
                    header=header(p.utime, "map"), child_frame_id="base_link",
                    transform=T["geometry_msgs/msg/Transform"](
                        translation=Vec(x=p.x_m, y=p.y_m, z=0.0),
                        rotation=Quat(x=qx, y=qy, z=qz, w=qw)))])
                put("/tf", tfm, p.utime, "tf2_msgs/msg/TFMessage")
            if c is not None:
                v = (c.left_mps + c.right_mps) / 2.0
                om = (c.right_mps - c.left_mps) / robot.WHEEL_BASE_M
                put("/cmd_vel", T["geometry_msgs/msg/Twist"](linear=Vec(x=v, y=0.0, z=0.0),
                                                             angular=Vec(x=0.0, y=0.0, z=om)),
                    f.utime, "geometry_msgs/msg/Twist")
    return counts


def map_of(log, given):
    if given:
        return given
    try:
        with open(log + ".json") as f:
            return json.load(f).get("map")
    except (OSError, ValueError):
        return None


def main(argv):
    ap = cli.Parser("it2 mcap", __doc__)
    ap.add_argument("log")
    ap.add_argument("--out", required=True, help="the Foxglove MCAP file to write")
    ap.add_argument("--ros2", metavar="DIR", help="also a ROS 2 bag (MCAP storage) in DIR")
    ap.add_argument("--map", help="the run's map (default: the one LOG.json names)")
    ap.add_argument("--range-origin", choices=("centre", "surface"), default="centre",
                    help="where the run's ranges were measured from (it2sim's option)")
    a = ap.parse_args(argv)
    path = map_of(a.log, a.map)
    if not path:
        ap.error("no map: give --map (LOG.json, which it2 log writes, names none)")
    try:
        m = geometry.load_map(path)
        run = read_log(a.log)
    except (OSError, ValueError) as e:
        print("error: mcap_export: %s" % e, file=sys.stderr)
        return 1
    if not run.frames:
        print("error: mcap_export: %s: no frame of a run in the log" % a.log, file=sys.stderr)
        return 1
    counts = to_foxglove(run, m, a.range_origin, a.out)
    line = "mcap_export: %d frames -> %s (%s)" % (len(run.frames), a.out, ", ".join(
        "%s %d" % kv for kv in counts.items()))
    if a.ros2:
        if os.path.exists(a.ros2):
            print("error: mcap_export: %s exists (rosbags writes a new directory)" % a.ros2,
                  file=sys.stderr)
            return 1
        rc = to_ros2(run, a.range_origin, a.ros2)
        line += "; ROS 2 bag %s (%s)" % (a.ros2, ", ".join("%s %d" % kv for kv in rc.items()))
    print(line)
    return 0
