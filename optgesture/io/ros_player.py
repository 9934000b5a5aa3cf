r"""Send exported FollowJointTrajectory goals to a robot's controllers (ROS 2 or ROS 1).

::

    python -m optgesture.io.ros_player out/gesture_l_arm_controller_goal.yaml \\
        out/gesture_r_arm_controller_goal.yaml

Each goal file (``optgesture export --format ros``, one per arm with ``--per-arm``) goes to
the action named in its first-line comment (``--action`` overrides it, for one file), as a
``control_msgs/FollowJointTrajectory`` goal. Every arm gets the same start time,
``--delay`` seconds from now, so two arms on two controllers start together. The files'
convention picks the client: ROS 2 (``sec``/``nanosec``) through rclpy, ROS 1
(``secs``/``nsecs``, ``--ros 1`` at export) through rospy and actionlib. They are imported
only here: a missing one is a one-line error saying what to source.

The goal goes through the Python client, not the command line, so its size is not bounded
by the shell's 128 KiB argument limit. The message is filled from the file's fields
(``rosidl_runtime_py.set_message_fields`` in ROS 2, ``genpy``'s ``fill_message_args`` in
ROS 1, as ``ros2 action send_goal`` and ``rostopic pub`` do). Exit status: 0 when every goal
succeeded, 1 when one was rejected or failed, 2 on bad input or a missing ROS install.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from optgesture.errors import OptGestureError
from optgesture.io.ros_read import read_ros

TIMEOUT = 5.0  # [s] waiting for an action server
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class PlayerError(OptGestureError):
    """A goal cannot be sent: bad file, no action name, no ROS client library."""


@dataclass(frozen=True)
class Goal:
    """One goal file to send.

    Attributes:
        path: the goal file.
        action: the FollowJointTrajectory action to send it to.
        ros: the file's ROS version (1 or 2).
        fields: the goal's message fields, as the file holds them.
        duration: the trajectory's last ``time_from_start`` [s].

    """

    path: Path
    action: str
    ros: int
    fields: dict[str, Any]
    duration: float


def load_goals(paths: Sequence[str | Path], action: str | None = None) -> list[Goal]:
    """Read and check goal files (:func:`~optgesture.io.ros_read.read_ros`).

    Raises:
        PlayerError: a file is not a goal file, names no action and ``action`` is None,
            ``action`` is given for several files, or the files mix ROS 1 and ROS 2.

    """
    if action is not None and len(paths) != 1:
        raise PlayerError("--action names the action of one goal file; give one file")
    goals = []
    for path in paths:
        try:
            parsed = read_ros(path)
        except OptGestureError as exc:
            raise PlayerError(str(exc)) from None
        if "goal_time_tolerance" not in parsed:
            raise PlayerError(f"{path}: a JointTrajectory, not a goal: give the *_goal.yaml file")
        name = action or parsed["action"]
        if not name:
            raise PlayerError(f"{path}: the file names no action: give --action")
        with open(path, encoding="utf-8") as f:
            fields = yaml.load(f, Loader=_Loader)  # a safe loader
        goals.append(Goal(Path(path), name, parsed["ros"], fields, float(parsed["times"][-1])))
    versions = {g.ros for g in goals}
    if len(versions) > 1:
        raise PlayerError("the goal files mix ROS 1 and ROS 2 conventions: export them alike")
    return goals


def _missing(what: str, ros: int) -> PlayerError:
    setup = "/opt/ros/<distro>/setup.bash"
    other = "--ros 1 for ROS 1" if ros == 2 else "--ros 2 for ROS 2"
    return PlayerError(
        f"{what} is not importable: source your ROS {ros} install ({setup}) and its "
        f"control_msgs, or export with {other}"
    )


def send_ros2(goals: Sequence[Goal], delay: float) -> bool:
    """Send goals with rclpy, one start time for all; True when every goal succeeded."""
    try:
        import rclpy
        from control_msgs.action import FollowJointTrajectory
        from rclpy.action import ActionClient
        from rclpy.duration import Duration
        from rosidl_runtime_py import set_message_fields
    except ImportError as exc:
        raise _missing(exc.name or "rclpy", 2) from None
    rclpy.init()
    node = rclpy.create_node("optgesture_player")
    try:
        clients, messages = [], []
        for g in goals:
            client = ActionClient(node, FollowJointTrajectory, g.action)
            if not client.wait_for_server(timeout_sec=TIMEOUT):
                raise PlayerError(f"{g.path}: no action server {g.action} (after {TIMEOUT} s)")
            msg = FollowJointTrajectory.Goal()
            set_message_fields(msg, g.fields)
            clients.append(client)
            messages.append(msg)
        start = (node.get_clock().now() + Duration(seconds=delay)).to_msg()
        handles = []
        for g, client, msg in zip(goals, clients, messages, strict=True):
            msg.trajectory.header.stamp = start
            future = client.send_goal_async(msg)
            rclpy.spin_until_future_complete(node, future)
            if not future.result().accepted:
                print(f"{g.action}: goal rejected", file=sys.stderr)
                return False
            handles.append(future.result())
        ok = True
        for g, handle in zip(goals, handles, strict=True):
            future = handle.get_result_async()
            rclpy.spin_until_future_complete(node, future)
            result = future.result().result
            print(f"{g.action}: error_code {result.error_code} {result.error_string}".rstrip())
            ok = ok and result.error_code == 0
        return ok
    finally:
        node.destroy_node()
        rclpy.shutdown()


def send_ros1(goals: Sequence[Goal], delay: float) -> bool:
    """Send goals with actionlib, one start time for all; True when every goal succeeded."""
    try:
        import actionlib
        import rospy
        from control_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryGoal
        from genpy.message import fill_message_args
    except ImportError as exc:
        raise _missing(exc.name or "rospy", 1) from None
    rospy.init_node("optgesture_player", anonymous=True)
    clients, messages = [], []
    for g in goals:
        client = actionlib.SimpleActionClient(g.action, FollowJointTrajectoryAction)
        if not client.wait_for_server(rospy.Duration(TIMEOUT)):
            raise PlayerError(f"{g.path}: no action server {g.action} (after {TIMEOUT} s)")
        msg = FollowJointTrajectoryGoal()
        fill_message_args(msg, [g.fields])
        clients.append(client)
        messages.append(msg)
    start = rospy.Time.now() + rospy.Duration(delay)
    for client, msg in zip(clients, messages, strict=True):
        msg.trajectory.header.stamp = start
        client.send_goal(msg)
    ok = True
    for g, client in zip(goals, clients, strict=True):
        client.wait_for_result(rospy.Duration(delay + g.duration + 10.0))
        result = client.get_result()
        code = None if result is None else result.error_code
        print(f"{g.action}: error_code {code}")
        ok = ok and code == 0
    return ok


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="python -m optgesture.io.ros_player",
        description="Send exported FollowJointTrajectory goal files (ROS 2 or ROS 1).",
    )
    parser.add_argument("goals", nargs="+", help="*_goal.yaml files from optgesture export")
    parser.add_argument("--action", help="the action of the one goal file (default: its own)")
    parser.add_argument(
        "--delay", type=float, default=1.0, help="start this many seconds from now [s]"
    )
    args = parser.parse_args(argv)
    try:
        if not args.delay >= 0:
            raise PlayerError(f"--delay must be >= 0 s, got {args.delay}")
        goals = load_goals(args.goals, args.action)
        send = send_ros1 if goals[0].ros == 1 else send_ros2
        return 0 if send(goals, args.delay) else 1
    except PlayerError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
