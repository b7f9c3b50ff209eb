# An object placed in the map from several consistent bearing detections.
Header header                          # frame_id: map
string id                              # unique, stable, e.g. car_1
string label                           # object class, e.g. car, container
geometry_msgs/Pose pose                # position in m; orientation = facing direction when known
float64[9] position_covariance         # row-major 3x3, m^2
uint32 support                         # number of detections in the consensus set
float32 confidence                     # in [0, 1]
diagnostic_msgs/KeyValue[] attributes  # e.g. key=color value=red
