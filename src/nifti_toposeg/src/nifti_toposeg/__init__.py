"""nifti_toposeg: ROS-free topological segmentation of occupancy grids into a graph of regions
(spectral clustering after Brunskill, Kollar & Roy 2007; incremental updates after Liu, Colas &
Siegwart 2011)."""
from .params import SegmentationParams
from .model import Edge, Region, Segmentation
from .grid import downsample, updated_nodes, validate_grid, NodeGrid
from .segmenter import IncrementalSegmenter, segment

__all__ = ["SegmentationParams", "Edge", "Region", "Segmentation", "downsample", "updated_nodes",
           "validate_grid", "NodeGrid", "IncrementalSegmenter", "segment"]
