# The occupancy grid down-sampled into square nodes (nifti_toposeg's map_nodes nodelet). Node (row, col) of
# the node grid covers grid cells [row*s, (row+1)*s) x [col*s, (col+1)*s) of a lattice anchored at the first
# map's origin, s = cells_per_node; rows along +y as in nav_msgs/OccupancyGrid.
Header header              # frame_id: the map's frame; stamp: the map's stamp
uint32 revision            # increases with every output
float64 node_size          # m, side of a node (cells_per_node * map resolution)
uint32 cells_per_node
int32 first_row            # lattice index of node row 0 / column 0 of this message
int32 first_col
uint32 rows                # node grid size
uint32 cols
float32[] free_fraction    # rows * cols, row-major: fraction of the node's cells that are free
uint8[] free               # 1 where free_fraction >= min_free_fraction
uint8[] updated            # 1 where the node changed since the previous output (or is new)
float64 updated_free_area  # m^2 of nodes that are updated and free now or were free before
float64 free_area          # m^2 of all free nodes
geometry_msgs/Point[] free_centres  # centres of the free nodes, for display and planning
