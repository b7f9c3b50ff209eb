#!/usr/bin/env python3
"""Publishes a small nifti_msgs/TopologicalGraph at ~rate Hz (smoke test of the message chain).

Parameters: ~rate (float, Hz, default 5.0), ~frame_id (str, default map).
"""
import rospy
from geometry_msgs.msg import Point
from nifti_msgs.msg import GraphEdge, GraphNode, TopologicalGraph


def make_graph(revision, frame_id):
    graph = TopologicalGraph()
    graph.header.stamp = rospy.Time.now()
    graph.header.frame_id = frame_id
    graph.revision = revision
    graph.nodes = [
        GraphNode(id=1, kind=GraphNode.KIND_REGION, centroid=Point(2.0, 3.0, 0.0), area=24.0, convexity=0.9),
        GraphNode(id=2, kind=GraphNode.KIND_REGION, centroid=Point(8.0, 3.0, 0.0), area=12.5, convexity=0.7),
        GraphNode(id=3, kind=GraphNode.KIND_APPROACH, centroid=Point(9.0, 5.0, 0.0),
                  object_id='car_1', side=GraphNode.SIDE_BACK),
    ]
    graph.edges = [GraphEdge(from_id=1, to_id=2, distance=6.0, capacity=1.5),
                   GraphEdge(from_id=2, to_id=3, distance=2.2, capacity=2.0)]
    return graph


def main():
    rospy.init_node('graph_talker')
    rate_hz = rospy.get_param('~rate', 5.0)
    frame_id = rospy.get_param('~frame_id', 'map')
    if rate_hz <= 0:
        rospy.logerr('~rate must be positive, got %s; using 5.0', rate_hz)
        rate_hz = 5.0
    pub = rospy.Publisher('graph', TopologicalGraph, queue_size=10)
    rate = rospy.Rate(rate_hz)
    revision = 0
    while not rospy.is_shutdown():
        revision += 1
        pub.publish(make_graph(revision, frame_id))
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
