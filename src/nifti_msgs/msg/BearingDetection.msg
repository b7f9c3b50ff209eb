# One detection in one camera image, as a ray in the map frame.
Header header                     # stamp: the image stamp; frame_id: frame of origin/direction (map)
string label                      # object class, e.g. car, container
string detector                   # which detector produced it, e.g. car_category, online_ferns
string instance_id                # learnt instance for instance detectors; empty for category detections
float32 confidence                # in [0, 1]
geometry_msgs/Point origin        # camera centre at the image stamp, m
geometry_msgs/Vector3 direction   # unit vector from the camera centre through the box centre
sensor_msgs/RegionOfInterest box  # image box, pixels
string color                      # colour name of the box's pixels (nifti_vision.colors), "" unknown
