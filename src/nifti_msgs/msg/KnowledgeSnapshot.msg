# The robot's current domain knowledge as the robot node (RRN) builds it from perception: the planner's
# knowledge base is rebuilt from it after an engine restart.
Header header                 # frame_id: map
uint32 revision               # increases with every change
TopologicalGraph graph        # regions and approach nodes
LocalizedObject[] objects
bool robot_pose_known
geometry_msgs/Pose robot_pose # in the map frame
int32 robot_node              # id of the region node the robot is in; -1 when unknown
diagnostic_msgs/KeyValue[] components  # key = component (slam, navigation, vision), value = running processes
