import math
from types import SimpleNamespace as NS

import numpy as np
import pytest
import rospy
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion
from visualization_msgs.msg import Marker

from nifti_msgs.msg import DialogueHistory, DialogueTurn, LocalizedObject, Plan, PlanStep, TaskRequest
from nifti_ocu import RateLimiter, detection_boxes, encode_jpeg, image_array, match_object
from nifti_ocu import convert

OBJECTS = [{"id": "car_1", "label": "car", "x": 10.0, "y": 0.0}, {"id": "car_2", "label": "car", "x": 10.0, "y": 5.0},
           {"id": "container_1", "label": "container", "x": 10.0, "y": 0.5}]


def test_image_array_converts_rgb_to_bgr_and_honours_the_step():
    data = bytes([255, 0, 0, 0, 0, 255, 9, 9])      # one row: red, blue, 2 padding bytes
    image = image_array("rgb8", 1, 2, 8, data)
    assert image.shape == (1, 2, 3) and image[0, 0].tolist() == [0, 0, 255] and image[0, 1].tolist() == [255, 0, 0]


@pytest.mark.parametrize("args, reason", [(("yuv422", 1, 1, 2, b"ab"), "cannot show"),
                                          (("rgb8", 2, 2, 6, b"\x00" * 6), "holds")])
def test_image_array_refuses_what_it_cannot_show(args, reason):
    with pytest.raises(ValueError, match=reason):
        image_array(*args)


def test_encode_jpeg_shrinks_wide_frames():
    jpeg, scale = encode_jpeg(np.zeros((256, 2048, 3), np.uint8), max_width=1024)
    assert jpeg[:2] == b"\xff\xd8" and scale == 0.5


def test_a_detection_ray_selects_the_object_it_passes():
    assert match_object("car", (0, 0), (1, 0), OBJECTS) == "car_1"
    assert match_object("car", (0, 0), (10, 4.6), OBJECTS) == "car_2"
    assert match_object("car", (0, 0), (-1, 0), OBJECTS) == ""            # behind the camera
    assert match_object("car", (0, 0), (0, 1), OBJECTS) == ""             # far from every car
    assert match_object("container", (0, 0), (1, 0), OBJECTS) == "container_1"


def test_detection_boxes_are_scaled_to_the_jpeg():
    boxes = detection_boxes([{"label": "car", "detector": "car_category", "confidence": 0.9, "origin": (0, 0),
                              "direction": (1, 0), "box": (100, 40, 60, 20)}], OBJECTS, 0.5)
    assert boxes == [{"label": "car", "detector": "car_category", "confidence": 0.9, "box": [50, 20, 30, 10],
                      "object_id": "car_1"}]


def test_rate_limiter_keeps_the_rate():
    limiter = RateLimiter(5.0)
    passed = sum(limiter.ready(t / 100.0) for t in range(300))     # 3 s at 100 Hz
    assert passed == 15


def test_plan_and_dialogue_messages():
    step = PlanStep(index=0, action="goto_node", arguments=["3"], status=PlanStep.RUNNING)
    plan = Plan(plan_id=4, task=TaskRequest(task="visit_node", arguments=["3"]), steps=[step], status=Plan.RUNNING)
    plan.header.stamp = rospy.Time(12)
    d = convert.plan_dict(plan)
    assert d["status"] == "running" and d["steps"][0]["status"] == "running" and d["stamp"] == 12.0
    history = DialogueHistory(turns=[DialogueTurn(stamp=rospy.Time(5), speaker=0, text="explore", source=1),
                                     DialogueTurn(stamp=rospy.Time(6), speaker=1, text="I found a car.", kind=0)])
    turns = convert.dialogue_message(history)["turns"]
    assert turns[0]["speaker"] == "operator" and turns[0]["source"] == "speech" and turns[0]["kind"] == ""
    assert turns[1]["speaker"] == "robot" and turns[1]["kind"] == "report"


def test_objects_get_yaw_colour_and_box_size():
    half = math.sqrt(0.5)
    obj = LocalizedObject(id="car_1", label="car", pose=Pose(Point(1, 2, 0), Quaternion(0, 0, half, half)),
                          attributes=[KeyValue("color", "red")])
    d = convert.object_dicts([obj], {"car": [4.3, 1.8]})[0]
    assert d["yaw"] == pytest.approx(math.pi / 2, abs=1e-3) and d["color"] == "red" and d["length"] == 4.3


def test_path_and_frontiers():
    poses = [PoseStamped(pose=Pose(position=Point(x * 0.01, 0, 0))) for x in range(101)]
    points = convert.path_points(poses, min_step=0.1)
    assert len(points) == 11 and points[-1] == [1.0, 0.0]
    markers = [Marker(action=Marker.DELETEALL), Marker(action=Marker.ADD, pose=Pose(position=Point(1, 2, 0)))]
    markers[1].scale.x = 0.5
    assert convert.frontier_points(markers) == [[1.0, 2.0, 0.5]]


def test_status_line():
    message = convert.status_message({"slam": "mapping", "navigation": ""}, True, 0.42)
    assert message["line"] == "planner up | slam: mapping | navigation: idle | 0.42 m/s"
    assert not convert.status_message({}, False)["planner"]
