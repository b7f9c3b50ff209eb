<!-- Navigation (nifti_nav): action servers /nav/{goto_pose,goto_node,move,explore}; /map, /scan and tf in,
     /cmd_vel out. roslaunch launch/nav.launch (with SLAM running). Parameters: nav_node.py's docstring. -->
<launch>
  <node pkg="nifti_nav" type="nav_node.py" name="nav" output="screen"/>
</launch>
