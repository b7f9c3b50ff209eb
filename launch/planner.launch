<!-- Logic-based control (nifti_planner): the robot node (RRN: knowledge from perception, actions to the robot)
     and the service node (RSN: Prolog planner, execution monitor, services for user interfaces).
     roslaunch launch/planner.launch (with nav, toposeg and optionally vision running), then e.g.
       rosservice call /planner/post_task "task: {task: visit_node, arguments: ['3', 'distance']}"
       rosservice call /planner/interrupt "{plan_id: 0, reason: 'stop'}"
       rostopic echo /planner/plan
     Parameters: the nodes' docstrings (src/nifti_planner/scripts). -->
<launch>
  <node pkg="nifti_planner" type="rrn_node.py" name="rrn" output="screen"/>
  <node pkg="nifti_planner" type="rsn_node.py" name="rsn" output="screen"/>
</launch>
