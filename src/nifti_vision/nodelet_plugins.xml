<library path="lib/libnifti_vision_nodelets">
  <class name="nifti_vision/LocalizerNodelet" type="nifti_vision::LocalizerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Places objects in the map from bearing detections (greedy RANSAC, Algorithm 3 of the
      paper), keeps them with stable ids and publishes localized_objects and box markers.</description>
  </class>
</library>
