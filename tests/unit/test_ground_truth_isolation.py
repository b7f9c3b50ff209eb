from nifti_integration_tests.ground_truth import ground_truth_violations


def test_robot_nodes_reading_ground_truth_are_reported():
    subscriptions = [
        ("/ground_truth/odom", ["/rviz_1699", "/slam"]),
        ("/ground_truth/objects", ["/evaluation/vision_score"]),
        ("/scan", ["/slam"]),
    ]
    assert ground_truth_violations(subscriptions) == [("/ground_truth/odom", "/slam")]


def test_evaluation_and_viewing_are_allowed():
    assert ground_truth_violations([("/ground_truth/markers", ["/rviz", "/evaluation/x"])]) == []
