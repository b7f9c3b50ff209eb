# Region labels over a grid aligned with nav_msgs/OccupancyGrid conventions:
# row-major, cell (0, 0) at info.origin, rows along +y. 0 = not free space, otherwise a GraphNode id.
Header header            # frame_id: map
nav_msgs/MapMetaData info
uint32 revision          # the TopologicalGraph revision these labels belong to
int32[] labels           # info.width * info.height entries
