Header header
BearingDetection[] detections
