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
    merge_ratio: float = 0.7
    """Merge two touching regions when passage width >= merge_ratio * min(width of the two regions);
    passage = 2 * the largest clearance bottleneck of a graph edge across their border, width = minor-axis extent
    of the region's nodes. 0 disables merging. Not applied in k_mode 'fixed'."""
    local_merge_ratio: float = 0.75
    """Also merge two touching regions when passage width >= local_merge_ratio * the widest free space
    (2 * clearance) within local_merge_radius of their border: the border does not sit at a narrowing,
    as when a corridor of any shape is cut into pieces. 0 disables. Not applied in k_mode 'fixed'."""
    local_merge_radius: float = 1.0
    """m, how far from the border local_merge_ratio looks for wider space (in graph edges of up to
    edge_radius: ceil(local_merge_radius / edge_radius) hops)."""
    min_region_area: float = 2.0
    """Regions (and stray fragments of a region) smaller than this go to the neighbour they share the
    longest border with."""
    obs_threshold: float = 4.0
    """IncrementalSegmenter: re-segment only when the nodes updated since the last output that are
    free now or were free then cover at least this area (Liu et al.'s Obs_t)."""
    recluster: str = "window"
    """IncrementalSegmenter: 'window' re-clusters the regions that hold or border changed nodes, but only
    their nodes within window_radius of the change (the rest keeps its ids; an incremental update of a
    10,000 node map costs about a fifth of a full one); 'affected' re-clusters those regions whole; 'all'
    re-clusters the whole map at every update (Liu et al.). In every mode new regions are registered
    against the old ones by maximum overlap. On a recorded SLAM run 'affected' with sticky_ids left
    laser-wedge fragments that never merged (21 regions where a one-off segmentation finds 6)."""
    window_radius: float = 8.0
    """IncrementalSegmenter with recluster 'window': m (along the node graph) around the changed nodes
    within which the affected regions are re-clustered; their parts farther away keep their ids and
    the re-clustered pieces rejoin them across wide passages (merge_ratio, local_merge_ratio)."""
    sticky_ids: bool = False
    """IncrementalSegmenter: nodes that had a region id keep it when their regions are re-clustered;
    only new nodes follow the new clusters (see switch_share): ids change far less (1.6% of nodes per
    update instead of 13% on a growing disc) but early, badly placed borders stay. False: every
    re-clustered node takes the id of its new cluster (ids matched by maximum overlap)."""
    merge_hysteresis: float = 0.15
    """IncrementalSegmenter: two touching pieces that mostly belonged to two different regions at the
    last output merge only when the passage between them passes the merge criteria (merge_ratio,
    local_merge_ratio) by this margin, i.e. is (1 + merge_hysteresis) times as wide as they ask: a
    border near the threshold does not come and go as more of the map is seen (on a growing ipa map a
    ring corridor's pieces merged, split and merged again). Pieces of one old region, and new space,
    use the plain criteria. 0 disables."""
    stick_share: float = 1.0
    """IncrementalSegmenter: after re-clustering, a group of nodes of an old region that landed in
    another cluster returns to its old region when it touches it and is at most this share of its
    new cluster (a border that moved a little stays where it was; larger changes follow the new
    clustering, and fragments left behind join a neighbour). 0 disables."""
    stick_tolerance: float = 0.1
    """IncrementalSegmenter: with stick_share, a moved border goes back to where it was only when the
    passage there is at most (1 + stick_tolerance) times the passage at the new border."""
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
            (0 <= self.local_merge_ratio <= 1, "local_merge_ratio must be in [0, 1]"),
            (self.local_merge_radius >= 0, "local_merge_radius must be >= 0"),
            (self.min_region_area >= 0, "min_region_area must be >= 0"),
            (self.obs_threshold >= 0, "obs_threshold must be >= 0"),
            (self.recluster in ("affected", "all", "window"), "recluster must be 'window', 'affected' or 'all'"),
            (self.window_radius > 0, "window_radius must be > 0"),
            (self.merge_hysteresis >= 0, "merge_hysteresis must be >= 0"),
            (0 <= self.stick_share <= 1, "stick_share must be in [0, 1]"),
            (self.stick_tolerance >= 0, "stick_tolerance must be >= 0"),
            (0 <= self.switch_share <= 1, "switch_share must be in [0, 1]"),
            (0 <= self.switch_budget <= 1, "switch_budget must be in [0, 1]"),
        ]
        for ok, reason in checks:
            if not ok:
                raise ValueError(reason)
