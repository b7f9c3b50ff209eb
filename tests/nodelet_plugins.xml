<library path="lib/libnifti_integration_tests_nodelets">
  <class name="nifti_integration_tests/GraphRelayNodelet"
         type="nifti_integration_tests::GraphRelayNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Relays nifti_msgs/TopologicalGraph from ~input to ~output after checking that every edge
      names existing nodes; inconsistent graphs are rejected with a warning.</description>
  </class>
</library>
