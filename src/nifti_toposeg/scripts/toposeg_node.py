#!/usr/bin/env python3
"""Topological segmentation node: the thin ROS layer over nifti_toposeg.IncrementalSegmenter.

In: `map` (nav_msgs/OccupancyGrid), `map_nodes` (nifti_msgs/MapNodes from the map_nodes nodelet: the trigger).
Out (latched): `topological_graph` (nifti_msgs/TopologicalGraph), `region_labels` (nifti_msgs/RegionLabelMap),
`~markers` (visualization_msgs/MarkerArray: coloured regions, centroids, edges, ids).
When the nodelet reports at least ~obs_threshold m^2 of changed free nodes since the last segmentation, the
latest map is re-segmented; region ids stay stable. Parameters: every field of
nifti_toposeg.SegmentationParams as ~<name> (documented there and in the README), plus ~marker_cell (0.25 m).
"""
import dataclasses
import threading
import time

import numpy as np
import rospy
from rospy.numpy_msg import numpy_msg
from geometry_msgs.msg import Point
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from nifti_msgs.msg import GraphEdge, GraphNode, MapNodes, RegionLabelMap, TopologicalGraph
from nifti_toposeg import IncrementalSegmenter, SegmentationParams
from nifti_toposeg.colors import region_rgb


def params_from_ros():
    """SegmentationParams from private parameters; invalid values are reported and the defaults kept."""
    values = {}
    for f in dataclasses.fields(SegmentationParams):
        values[f.name] = type(f.default)(rospy.get_param("~" + f.name, f.default))
    params = SegmentationParams(**values)
    try:
        params.validate()
    except ValueError as e:
        rospy.logerr("toposeg: invalid parameters (%s); using the defaults", e)
        params = SegmentationParams()
    return params


def region_color(region_id, alpha=1.0):
    """The region's colour (nifti_toposeg.colors) as a marker colour."""
    return ColorRGBA(*region_rgb(region_id), alpha)


def grid_array(msg):
    """The map's cells as an int8 (rows, cols) array; ValueError with a reason when malformed."""
    info = msg.info
    if len(msg.data) != info.width * info.height:
        raise ValueError("%d cells for %d x %d" % (len(msg.data), info.width, info.height))
    q = info.origin.orientation
    if abs(q.x) + abs(q.y) + abs(q.z) > 1e-6:
        raise ValueError("rotated map origins are not supported")
    return np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)


class ToposegNode:
    def __init__(self):
        self.params = params_from_ros()
        self.marker_cell = float(rospy.get_param("~marker_cell", 0.25))
        self.segmenter = IncrementalSegmenter(self.params)
        self.lock = threading.Lock()
        self.latest_map = None
        self.pending_area = 0.0
        self.nodes_seen = False
        self.result = None
        self.graph_pub = rospy.Publisher("topological_graph", TopologicalGraph, queue_size=1, latch=True)
        self.labels_pub = rospy.Publisher("region_labels", numpy_msg(RegionLabelMap), queue_size=1, latch=True)
        self.markers_pub = rospy.Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        # numpy_msg: the cells as arrays, not tuples of ~10^6 Python ints (~40 ms a message each way)
        rospy.Subscriber("map", numpy_msg(OccupancyGrid), self.on_map, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("map_nodes", MapNodes, self.on_nodes, queue_size=5)
        rospy.loginfo("toposeg: %.2f m nodes, k_mode %s, re-segment after %.1f m^2 of change",
                      self.params.node_size, self.params.k_mode, self.params.obs_threshold)

    def on_map(self, msg):
        with self.lock:
            self.latest_map = msg
            # Nodes may come before the first map (both latched): segment as soon as both are there.
            waiting = self.result is None and self.nodes_seen
        if waiting:
            self.segment(msg)

    def on_nodes(self, msg):
        with self.lock:
            self.nodes_seen = True
            self.pending_area += msg.updated_free_area
            first = self.result is None
            if self.latest_map is None or (not first and self.pending_area < self.params.obs_threshold):
                return
            grid_msg = self.latest_map
            self.pending_area = 0.0
        self.segment(grid_msg)

    def segment(self, grid_msg):
        try:
            grid = grid_array(grid_msg)
            started = time.perf_counter()
            info = grid_msg.info
            result = self.segmenter.update(grid, info.resolution, (info.origin.position.x, info.origin.position.y))
        except ValueError as e:
            rospy.logwarn_throttle(5.0, "toposeg: map rejected, the last graph stays: %s", e)
            return
        if not result.changed and self.result is not None:
            return
        rospy.loginfo("toposeg: revision %d: %d regions, %d edges in %.2f s", result.revision, len(result.regions),
                      len(result.edges), time.perf_counter() - started)
        self.result = result
        self.publish(result, grid_msg)

    def publish(self, result, grid_msg):
        header = grid_msg.header
        graph = TopologicalGraph(header=header, revision=result.revision)
        for r in result.regions:
            graph.nodes.append(GraphNode(id=r.id, kind=GraphNode.KIND_REGION, centroid=Point(r.centroid[0], r.centroid[1], 0.0),
                                         area=r.area, convexity=r.convexity))
        for e in result.edges:
            graph.edges.append(GraphEdge(from_id=e.a, to_id=e.b, distance=e.distance, capacity=e.capacity))
        self.graph_pub.publish(graph)
        labels = RegionLabelMap(header=header, info=grid_msg.info, revision=result.revision)
        labels.labels = np.ascontiguousarray(result.labels, dtype=np.int32).ravel()
        self.labels_pub.publish(labels)
        self.markers_pub.publish(self.markers(result, grid_msg))

    def markers(self, result, grid_msg):
        header, info = grid_msg.header, grid_msg.info
        out = MarkerArray()
        out.markers.append(Marker(header=header, action=Marker.DELETEALL))
        stride = max(1, int(round(self.marker_cell / info.resolution)))
        sampled = result.labels[::stride, ::stride]
        rows, cols = np.nonzero(sampled)
        cells = Marker(header=header, ns="regions", id=0, type=Marker.CUBE_LIST, action=Marker.ADD)
        cells.pose.orientation.w = 1.0
        cells.scale.x = cells.scale.y = stride * info.resolution
        cells.scale.z = 0.01
        x0 = info.origin.position.x + (0.5 * stride) * info.resolution
        y0 = info.origin.position.y + (0.5 * stride) * info.resolution
        palette = {r.id: region_color(r.id, 0.45) for r in result.regions}
        for row, col in zip(rows.tolist(), cols.tolist()):
            cells.points.append(Point(x0 + col * stride * info.resolution, y0 + row * stride * info.resolution, 0.0))
            cells.colors.append(palette[int(sampled[row, col])])
        out.markers.append(cells)
        centroids = {r.id: r.centroid for r in result.regions}
        for r in result.regions:
            dot = Marker(header=header, ns="centroids", id=r.id, type=Marker.SPHERE, action=Marker.ADD)
            dot.pose.position = Point(r.centroid[0], r.centroid[1], 0.1)
            dot.pose.orientation.w = 1.0
            dot.scale.x = dot.scale.y = dot.scale.z = 0.4
            dot.color = region_color(r.id)
            out.markers.append(dot)
            text = Marker(header=header, ns="ids", id=r.id, type=Marker.TEXT_VIEW_FACING, action=Marker.ADD)
            text.pose.position = Point(r.centroid[0], r.centroid[1], 0.6)
            text.pose.orientation.w = 1.0
            text.scale.z = 0.5
            text.color = ColorRGBA(1.0, 1.0, 1.0, 1.0)
            text.text = "%d (%.0f m2)" % (r.id, r.area)
            out.markers.append(text)
        edges = Marker(header=header, ns="edges", id=0, type=Marker.LINE_LIST, action=Marker.ADD)
        edges.pose.orientation.w = 1.0
        edges.scale.x = 0.08
        edges.color = ColorRGBA(1.0, 1.0, 0.2, 0.9)
        for e in result.edges:
            for end in (e.a, e.b):
                edges.points.append(Point(centroids[end][0], centroids[end][1], 0.1))
        out.markers.append(edges)
        return out


def main():
    rospy.init_node("toposeg")
    ToposegNode()
    rospy.spin()


if __name__ == "__main__":
    main()
