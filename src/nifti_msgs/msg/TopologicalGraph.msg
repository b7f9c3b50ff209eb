# The topological graph of the explored area. Node ids are unique; every edge names two of them.
Header header            # frame_id: map
uint32 revision          # increases with every change of nodes or edges
GraphNode[] nodes
GraphEdge[] edges
