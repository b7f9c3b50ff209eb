"""Parameters of the topological segmentation, with their documented defaults."""
from dataclasses import dataclass


@dataclass
class SegmentationParams:
    """All tunables of the segmentation core. Lengths in metres, areas in square metres."""

    free_threshold: int = 25
    """A cell is free when 0 <= value < free_threshold (ROS occupancy 0..100; -1 unknown)."""
    occupied_threshold: int = 65
    """A cell is occupied when value >= occupied_threshold (only used for the node statistics)."""
    node_size: float = 0.5
    """Edge length of a node (a square zone of the fine grid). 0.5 m keeps 0.8-1 m doors as free nodes;
    at 1.0 m most doors become non-free nodes and rooms fall apart into disconnected components."""
    min_free_fraction: float = 0.5
    """A node is free when at least this fraction of its cells is free."""
    clutter_area: float = 0.5
    """Obstacles (non-free connected blobs) smaller than this are ignored for clearance and line of
    sight: furniture legs, small tables and map noise do not make passages look narrow. They stay
    non-free for the labels."""
    edge_radius: float = 1.0
    """Free nodes whose centres are at most this far apart are joined if they see each other."""
    sigma: float = 1.0
    """Weight of an edge: exp(-l / sigma^2), l the distance between node centres (m)."""
    clearance_weighting: float = 1.0
    """Exponent gamma: weights are further multiplied by (smallest clearance along the edge / 1 m)^gamma
    (clipped to [0.05, 1]), so that narrow passages weigh less; 0 gives the plain Brunskill weights."""
    laplacian: str = "sym"
    """'sym': L = I - D^-1/2 W D^-1/2; 'rw': L = I - D^-1 W (solved as the generalized problem)."""
    k_mode: str = "hierarchical"
    """'fixed' (k clusters over the map), 'eigengap' (k at the largest gap among the first max_k
    eigenvalues of each component), or 'hierarchical' (spectral k-means applied recursively until
    pieces are at most leaf_area, then merging across wide passages)."""
    k: int = 8
    """Number of clusters in k_mode 'fixed' (spread over the connected components by area)."""
    max_k: int = 60
    """Largest k the eigengap search looks at."""
    leaf_area: float = 12.0
    """Hierarchical mode: pieces larger than this are split further (over-segmentation)."""
    branching: int = 8
    """Hierarchical mode: most clusters made in one spectral step."""
    refine_boundaries: bool = True
    """Move region borders to the narrowest passage (watershed of node clearance from region cores)."""
    merge_ratio: float = 0.65
    """Merge two touching regions when passage width >= merge_ratio * min(width of the two regions);
    passage = 2 * the largest clearance bottleneck of a graph edge across their border, width = minor-axis extent
    of the region's nodes. 0 disables merging. Not applied in k_mode 'fixed'."""
    min_region_area: float = 2.0
    """Regions (and stray fragments of a region) smaller than this go to the neighbour they share the
    longest border with."""
    obs_threshold: float = 4.0
    """IncrementalSegmenter: re-segment only when the nodes updated since the last output that are
    free now or were free then cover at least this area (Liu et al.'s Obs_t)."""
    recluster: str = "all"
    """IncrementalSegmenter: 'all' re-clusters the whole map at every update and registers the new regions
    against the old ones by maximum overlap (Liu et al.); 'affected' re-clusters only the regions that hold
    or border changed nodes (faster on large maps). On a recorded SLAM run 'affected' with sticky_ids left
    laser-wedge fragments that never merged (21 regions where a one-off segmentation finds 6)."""
    sticky_ids: bool = False
    """IncrementalSegmenter: nodes that had a region id keep it when their regions are re-clustered;
    only new nodes follow the new clusters (see switch_share): ids change far less (1.6% of nodes per
    update instead of 13% on a growing disc) but early, badly placed borders stay. False: every
    re-clustered node takes the id of its new cluster (ids matched by maximum overlap)."""
    switch_share: float = 0.6
    """IncrementalSegmenter with sticky_ids: already labelled nodes that the re-clustering puts into a
    new region made mostly of new nodes move to it when they are less than this share of their old
    region (the rest of the old region keeps its id); 0 never moves them."""
    switch_budget: float = 0.08
    """IncrementalSegmenter with sticky_ids: most already labelled nodes (share of all of them) that one
    update moves to new regions."""
    random_state: int = 0
    """Seed of k-means, so that results are reproducible."""

    def validate(self):
        """Raise ValueError with a reason when a parameter is out of range."""
        checks = [
            (0 < self.free_threshold <= 101, "free_threshold must be in 1..101"),
            (self.node_size > 0, "node_size must be > 0"),
            (0 < self.min_free_fraction <= 1, "min_free_fraction must be in (0, 1]"),
            (self.clutter_area >= 0, "clutter_area must be >= 0"),
            (self.edge_radius > 0, "edge_radius must be > 0"),
            (self.sigma > 0, "sigma must be > 0"),
            (self.clearance_weighting >= 0, "clearance_weighting must be >= 0"),
            (self.laplacian in ("sym", "rw"), "laplacian must be 'sym' or 'rw'"),
            (self.k_mode in ("fixed", "eigengap", "hierarchical"), "k_mode must be fixed, eigengap or hierarchical"),
            (self.k >= 1, "k must be >= 1"),
            (self.max_k >= 2, "max_k must be >= 2"),
            (self.leaf_area > 0, "leaf_area must be > 0"),
            (self.branching >= 2, "branching must be >= 2"),
            (self.merge_ratio >= 0, "merge_ratio must be >= 0"),
            (self.min_region_area >= 0, "min_region_area must be >= 0"),
            (self.obs_threshold >= 0, "obs_threshold must be >= 0"),
            (self.recluster in ("affected", "all"), "recluster must be 'affected' or 'all'"),
            (0 <= self.switch_share <= 1, "switch_share must be in [0, 1]"),
            (0 <= self.switch_budget <= 1, "switch_budget must be in [0, 1]"),
        ]
        for ok, reason in checks:
            if not ok:
                raise ValueError(reason)
