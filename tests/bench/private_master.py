"""For benchmarks that run a launch file on a ROS master of their own (a free port, so runs never meet)."""
import os
import signal
import socket
import subprocess

__all__ = ["free_port", "start_launch", "stop_launch"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_launch(args, env, log):
    """roslaunch ARGS in a session of its own (so stop_launch reaches every node), output to the file log."""
    return subprocess.Popen(["roslaunch"] + list(args), env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop_launch(launch, timeout=30):
    """SIGINT to the launch's session (roslaunch shuts its nodes down), SIGKILL after timeout seconds."""
    os.killpg(launch.pid, signal.SIGINT)
    try:
        launch.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(launch.pid, signal.SIGKILL)
