<library path="lib/libnifti_toposeg_nodelets">
  <class name="nifti_toposeg/MapNodesNodelet" type="nifti_toposeg::MapNodesNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Down-samples /map into square nodes on a fixed lattice and reports which changed
      (nifti_msgs/MapNodes on map_nodes); the toposeg node re-segments when enough free area changed.</description>
  </class>
</library>
