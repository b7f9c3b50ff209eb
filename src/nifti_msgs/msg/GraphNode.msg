# A node of the topological graph: a region of free space, or an approach node
# placed beside a localized object (front/back/left/right of it).
uint8 KIND_REGION=0
uint8 KIND_APPROACH=1

string SIDE_FRONT=front
string SIDE_BACK=back
string SIDE_LEFT=left
string SIDE_RIGHT=right

int32 id                      # unique within the graph; stable over revisions for the same region
uint8 kind                    # KIND_REGION or KIND_APPROACH
geometry_msgs/Point centroid  # m, in the graph's header frame (map)
float64 area                  # m^2 of free space (0 for approach nodes)
float64 convexity             # area / convex hull area, in (0, 1]; 0 when unknown
string object_id              # approach nodes: id of the LocalizedObject; empty for regions
string side                   # approach nodes: one of SIDE_*; empty for regions
