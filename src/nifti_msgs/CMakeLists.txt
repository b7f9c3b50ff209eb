cmake_minimum_required(VERSION 3.10)
project(nifti_msgs)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs nav_msgs sensor_msgs diagnostic_msgs actionlib_msgs)

add_message_files(FILES
  BearingDetection.msg
  BearingDetectionArray.msg
  Collision.msg
  DialogueHistory.msg
  DialogueTurn.msg
  GraphEdge.msg
  GraphNode.msg
  KnowledgeSnapshot.msg
  LocalizedObject.msg
  LocalizedObjectArray.msg
  MapNodes.msg
  OperatorTurn.msg
  Plan.msg
  PlanHistory.msg
  PlanStep.msg
  RegionLabelMap.msg
  RobotTurn.msg
  SyncAck.msg
  TaskRequest.msg
  TopologicalGraph.msg)
add_service_files(FILES
  GetPlannerStatus.srv
  InterruptTask.srv
  LearnInstance.srv
  PostTask.srv
  QueryKnowledge.srv
  Recognize.srv
  SaveMap.srv)
add_action_files(FILES
  ExecuteAction.action
  Explore.action
  GotoNode.action
  GotoPose.action
  Move.action)

generate_messages(DEPENDENCIES
  std_msgs geometry_msgs nav_msgs sensor_msgs diagnostic_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS
  message_runtime std_msgs geometry_msgs nav_msgs sensor_msgs diagnostic_msgs actionlib_msgs)
