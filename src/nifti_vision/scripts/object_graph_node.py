#!/usr/bin/env python3
"""Adds approach nodes of localized objects to the topological graph: the graph the planner receives.

In: `topological_graph` (nifti_msgs/TopologicalGraph, regions), `region_labels` (nifti_msgs/RegionLabelMap),
`map` (nav_msgs/OccupancyGrid), `localized_objects` (nifti_msgs/LocalizedObjectArray).
Out (latched): `planner_graph` (nifti_msgs/TopologicalGraph: the regions plus, per object, approach nodes
front/back/left/right of kind KIND_APPROACH with object_id and side, each linked to its region node(s)),
`planner_graph/markers` (visualization_msgs/MarkerArray).

Parameters (defaults): ~standoff 2.0 m (the camera sees the whole side from there), ~max_standoff 3.5 m, ~standoff_step 0.25 m, ~clearance 0.45 m,
~free_threshold 50, ~link_distance 1.0 m, ~id_base 100000 (approach node ids; region ids stay below),
~car_size [4.2, 1.8] m, ~container_size [6.0, 2.4] m (length, width).
"""
import math

import numpy as np
import rospy
from rospy.numpy_msg import numpy_msg
from geometry_msgs.msg import Point
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from nifti_msgs.msg import GraphEdge, GraphNode, LocalizedObjectArray, RegionLabelMap, TopologicalGraph
from nifti_vision.approach_nodes import ApproachNodeBuilder, ApproachParams, GridLayer, ObjectPose


def grid_layer(msg, data):
    info = msg.info
    return GridLayer(np.asarray(data).reshape(info.height, info.width), info.resolution,
                     (info.origin.position.x, info.origin.position.y))


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class ObjectGraphNode:
    def __init__(self):
        p = rospy.get_param
        params = ApproachParams(standoff=float(p("~standoff", 2.0)), max_standoff=float(p("~max_standoff", 3.5)),
                                standoff_step=float(p("~standoff_step", 0.25)),
                                clearance=float(p("~clearance", 0.45)), free_threshold=int(p("~free_threshold", 50)),
                                link_distance=float(p("~link_distance", 1.0)), id_base=int(p("~id_base", 100000)))
        params.sizes = {"car": tuple(p("~car_size", [4.2, 1.8])), "container": tuple(p("~container_size", [6.0, 2.4]))}
        self.builder = ApproachNodeBuilder(params)
        self.graph = self.labels = self.occupancy = None
        self.objects = []
        self.revision = 0
        self.graph_pub = rospy.Publisher("planner_graph", TopologicalGraph, queue_size=1, latch=True)
        self.marker_pub = rospy.Publisher("planner_graph/markers", MarkerArray, queue_size=1, latch=True)
        rospy.Subscriber("topological_graph", TopologicalGraph, self.on_graph, queue_size=1)
        # numpy_msg: the cells as arrays, not tuples of ~10^6 Python ints (~40 ms a message)
        rospy.Subscriber("region_labels", numpy_msg(RegionLabelMap), self.on_labels, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("map", numpy_msg(OccupancyGrid), self.on_map, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("localized_objects", LocalizedObjectArray, self.on_objects, queue_size=1)

    def on_graph(self, msg):
        if any(n.id >= self.builder.params.id_base for n in msg.nodes):
            rospy.logwarn_throttle(10, "object_graph: region ids reach id_base %d; approach ids may collide",
                                   self.builder.params.id_base)
        self.graph = msg
        self.update()

    def on_labels(self, msg):
        if len(msg.labels) != msg.info.width * msg.info.height:
            rospy.logwarn_throttle(10, "object_graph: region_labels has %d labels for %d x %d cells; ignored",
                                   len(msg.labels), msg.info.width, msg.info.height)
            return
        self.labels = grid_layer(msg, msg.labels)
        self.update()

    def on_map(self, msg):
        if len(msg.data) != msg.info.width * msg.info.height or msg.info.resolution <= 0:
            rospy.logwarn_throttle(10, "object_graph: malformed map (%d cells for %d x %d); ignored",
                                   len(msg.data), msg.info.width, msg.info.height)
            return
        self.occupancy = grid_layer(msg, msg.data)

    def on_objects(self, msg):
        objects = []
        for obj in msg.objects:
            pose = obj.pose
            values = (pose.position.x, pose.position.y, pose.orientation.z, pose.orientation.w)
            if not all(math.isfinite(v) for v in values):
                rospy.logwarn_throttle(10, "object_graph: object %s has a non-finite pose; kept the last one", obj.id)
                objects.extend(o for o in self.objects if o.id == obj.id)
                continue
            objects.append(ObjectPose(obj.id, obj.label, pose.position.x, pose.position.y, yaw_of(pose.orientation)))
        self.objects = objects
        self.update()

    def update(self):
        if self.graph is None:
            return
        out = TopologicalGraph(header=self.graph.header, nodes=list(self.graph.nodes), edges=list(self.graph.edges))
        approach = []
        if self.objects and self.labels is not None and self.occupancy is not None:
            centroids = {n.id: (n.centroid.x, n.centroid.y) for n in self.graph.nodes if n.kind == GraphNode.KIND_REGION}
            try:
                approach = self.builder.build(self.objects, self.occupancy, self.labels, centroids)
            except ValueError as error:
                rospy.logwarn_throttle(10, "object_graph: approach nodes not updated: %s", error)
                return
        for node in approach:
            out.nodes.append(GraphNode(id=node.id, kind=GraphNode.KIND_APPROACH, centroid=Point(node.x, node.y, 0.0),
                                       object_id=node.object_id, side=node.side))
            out.edges.extend(GraphEdge(from_id=node.id, to_id=region, distance=distance, capacity=capacity)
                             for region, distance, capacity in node.regions)
        self.revision += 1
        out.revision = self.revision
        self.graph_pub.publish(out)
        self.marker_pub.publish(self.markers(out.header, approach))

    def markers(self, header, approach):
        out = MarkerArray(markers=[Marker(action=Marker.DELETEALL)])
        for node in approach:
            sphere = Marker(header=header, ns="approach_nodes", id=node.id, type=Marker.SPHERE, action=Marker.ADD)
            sphere.pose.position = Point(node.x, node.y, 0.1)
            sphere.pose.orientation.w = 1.0
            sphere.scale.x = sphere.scale.y = sphere.scale.z = 0.3
            sphere.color = ColorRGBA(0.1, 0.8, 0.9, 0.9)
            text = Marker(header=header, ns="approach_labels", id=node.id, type=Marker.TEXT_VIEW_FACING,
                          action=Marker.ADD, text="%s %s" % (node.object_id, node.side))
            text.pose.position = Point(node.x, node.y, 0.6)
            text.pose.orientation.w = 1.0
            text.scale.z = 0.3
            text.color = ColorRGBA(1.0, 1.0, 1.0, 0.9)
            out.markers.extend([sphere, text])
        return out


def main():
    rospy.init_node("object_graph")
    ObjectGraphNode()
    rospy.spin()


if __name__ == "__main__":
    main()
