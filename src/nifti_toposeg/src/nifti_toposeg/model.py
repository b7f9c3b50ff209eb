"""Plain result types of the segmentation: regions, edges between them, and the whole segmentation."""
import json
from dataclasses import dataclass, field
from typing import List, Tuple

import numpy as np


@dataclass
class Region:
    """A region of free space: a node of the topological graph."""

    id: int
    centroid: Tuple[float, float]
    """(x, y) in the map frame, m: the centroid of the region's free cells, or the region's free cell
    nearest to it when the centroid falls outside the region."""
    area: float
    """m^2 of free cells labelled with this region."""
    convexity: float
    """area / convex hull area, in (0, 1]."""
    nodes: List[Tuple[int, int]] = field(default_factory=list)
    """(row, col) indices of the free nodes of the region in the node grid."""


@dataclass
class Edge:
    """An undirected edge between two regions that touch through free space."""

    a: int
    b: int
    distance: float
    """m, between the two centroids along the free-node graph (straight line when no path)."""
    capacity: float
    """m, width of the widest passage between the regions (narrowest cross-section of the best path)."""


@dataclass
class Segmentation:
    """Output of one segmentation run."""

    labels: np.ndarray
    """int32, same shape as the input grid (ROS row order): 0 = not free, otherwise a Region id."""
    regions: List[Region]
    edges: List[Edge]
    revision: int = 0
    """Increases whenever regions or edges change (IncrementalSegmenter); 0 for a one-off run."""
    changed: bool = True
    """False when an incremental update found too little new area and returned the previous result."""
    node_labels: np.ndarray = None
    """int32 over the node grid: region id of each free node, 0 elsewhere."""
    resolution: float = 0.0
    origin: Tuple[float, float] = (0.0, 0.0)

    def region(self, region_id):
        """The Region with this id (KeyError when absent)."""
        for r in self.regions:
            if r.id == region_id:
                return r
        raise KeyError(region_id)

    def to_dict(self):
        """The graph (without the label image) as plain Python types."""
        return {
            "revision": int(self.revision),
            "resolution": float(self.resolution),
            "origin": [float(self.origin[0]), float(self.origin[1])],
            "nodes": [
                {
                    "id": int(r.id),
                    "centroid": [round(float(r.centroid[0]), 4), round(float(r.centroid[1]), 4)],
                    "area": round(float(r.area), 4),
                    "convexity": round(float(r.convexity), 4),
                    "node_count": len(r.nodes),
                }
                for r in self.regions
            ],
            "edges": [
                {
                    "from_id": int(e.a),
                    "to_id": int(e.b),
                    "distance": round(float(e.distance), 4),
                    "capacity": round(float(e.capacity), 4),
                }
                for e in self.edges
            ],
        }

    def to_json(self, indent=1):
        """The graph as a JSON string (nodes with id, centroid, area, convexity; edges with ids,
        distance, capacity)."""
        return json.dumps(self.to_dict(), indent=indent)
