# An undirected edge between two graph nodes.
int32 from_id
int32 to_id
float64 distance   # m, between the nodes' centroids along free space
float64 capacity   # m, width of the narrowest passage between the two nodes
